"""bispec.measure, bispec.read and the Result they return."""
import numpy as np

from . import _bispec
from ._options import option_pairs

# Options of `bispec measure` about reading and writing files: the arrays replace them here.
_FILE_OPTIONS = {"input", "format", "dataset", "length-unit", "ptype", "output", "text", "overwrite",
                 "config"}


class Result:
    """A measurement (``kind == "measurement"``) or a combined suite (``kind == "combined"``).

    ``power`` and ``bispectrum`` are dicts of numpy arrays named as the columns of the output file
    (``k_lo k_hi k_center k_eff P n_modes``; ``i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B
    B_shot Q P1 P2 P3 var_gauss``, with ``multipoles=``: ``P0 P2 P4`` and ``B0_1 B2_1 ...`` with their
    ``_shot`` and ``_var_gauss``; for a combined file ``NAME_mean``/``NAME_err``), ``attrs`` the root
    attributes, ``options`` (measurements) every option as used.
    """

    def __init__(self, native, kind):
        self._native = native
        self.kind = kind
        self.power = native.power
        self.bispectrum = native.bispectrum
        self.attrs = native.attrs
        self.options = native.options if kind == "measurement" else {}

    def to_hdf5(self, path, overwrite=False):
        """Writes the file the program writes (same writer): under a temporary name, renamed when
        complete; an existing file is kept unless ``overwrite``. In an MPI run call it on one rank."""
        self._native.to_hdf5(str(path), overwrite)

    def to_text(self, path, overwrite=False):
        """The program's ``--text`` table (measurements only)."""
        if self.kind != "measurement":
            raise ValueError(f"{path}: only a measurement has a text table")
        self._native.to_text(str(path), overwrite)

    def __repr__(self):
        a = self.attrs
        return (f"<bispec.Result {self.kind}: {len(self.power['k_eff'])} P bins, "
                f"{len(self.bispectrum['i1'])} triangles, box {a['box_size']} Mpc/h, ngrid {a['ngrid']}>")


def _floating(array, name):
    a = np.asarray(array)
    if a.dtype not in (np.float32, np.float64):
        if not np.issubdtype(a.dtype, np.number):
            raise ValueError(f"{name} must be a numeric array, got dtype {a.dtype}")
        a = a.astype(np.float64)
    return np.ascontiguousarray(a)


def measure(positions=None, box=None, ngrid=None, weights=None, *, delta=None, redshift=0.0, comm=None,
            quiet=True, **options):
    """Power spectrum and bispectrum of particles or of a mesh, as ``bispec measure``.

    positions: (N, 3) array of this rank's particles in Mpc/h (float32 or float64; others are
        converted), wrapped into [0, box). With ``ngrid`` (FFT cells per side, even) and ``box``.
    weights: optional (N,) weights (the masses of a Gadget snapshot); shot noise from (sum w)^2/sum w^2.
    delta: instead of positions, an (N, N, N) mesh of the density contrast in C order (or of the
        density with ``mesh_kind="density"``), the whole mesh on every rank. ``box`` is required.
    redshift: recorded in ``attrs`` (the files' Header gives it to the program).
    comm: an mpi4py communicator (default: MPI_COMM_WORLD, one process without mpirun).
    quiet: the program's log on stdout when False.
    options: any other ``bispec measure`` option with ``_`` for ``-``: mas, interlace, deconvolve,
        dk, kmin, kmax, open_triangles, allow_aliasing, shot_noise, fnl, seed, precision, threads,
        cache_dir, memory_budget, mesh_kind.

    Returns a Result. Raises ValueError with the program's one-line message for a bad option or input.
    """
    if box is None:
        raise ValueError("box: required (the box side in Mpc/h)")
    if (positions is None) == (delta is None):
        raise ValueError("give exactly one of positions= and delta=")
    pairs = option_pairs(dict(options, ngrid=ngrid, quiet=quiet), _FILE_OPTIONS,
                         "pass the data as positions= or delta= and write with Result.to_hdf5")
    if positions is not None:
        positions = _floating(positions, "positions")
        if weights is not None:
            weights = _floating(weights, "weights")
        native = _bispec.measure_positions(positions, weights, float(box), pairs, float(redshift), comm)
    else:
        if weights is not None:
            raise ValueError("weights: only with positions=")
        native = _bispec.measure_delta(_floating(delta, "delta"), float(box), pairs, float(redshift), comm)
    return Result(native, "measurement")


def read(path):
    """Reads a ``bispec measure`` or ``bispec combine`` HDF5 output into a Result."""
    path = str(path)
    if _bispec.file_kind(path) == "combined":
        return Result(_bispec.read_combined(path), "combined")
    return Result(_bispec.read_measurement(path), "measurement")
