"""bispec.slab_layout, bispec.paint and the Mesh it returns: meshes distributed over the ranks."""
from typing import NamedTuple, Optional, Tuple

import numpy as np

from . import _bispec
from ._options import floating, option_pairs


class SlabLayout(NamedTuple):
    """This rank's slab of an ngrid^3 mesh, as FFTW-MPI splits it along the first axis (x).

    The rank owns the x-planes ``first_plane .. first_plane + planes - 1`` (``planes`` may be 0 on
    a rank with none); ``shape`` is the array it passes as ``measure(delta=...)``:
    ``(planes, ngrid, ngrid)``, i.e. ``whole_mesh[slices]``."""

    ngrid: int
    first_plane: int
    planes: int
    shape: Tuple[int, int, int]

    @property
    def slices(self) -> slice:
        """The slice of the x-axis of the whole mesh that this rank owns."""
        return slice(self.first_plane, self.first_plane + self.planes)


def slab_layout(ngrid: int, comm=None) -> SlabLayout:
    """This rank's slab of an ngrid^3 mesh on ``comm`` (an mpi4py communicator; default
    MPI_COMM_WORLD, one process without mpirun), the planes ``measure(delta=...)`` takes from it.

    The same split as the program's FFTs (FFTW-MPI slabs along x): fill
    ``np.empty(layout.shape)`` with the x-planes ``layout.slices`` of the field (a pmesh or
    nbodykit user: the planes of their own part). Collective: call it on every rank of ``comm``.
    ngrid must be even and >= 4 (ValueError otherwise). Returns SlabLayout(ngrid, first_plane,
    planes, shape); at one process (0, ngrid, (ngrid, ngrid, ngrid)), the whole mesh."""
    if isinstance(ngrid, bool) or not isinstance(ngrid, (int, np.integer)):
        raise ValueError(f"ngrid: an even integer >= 4, got {ngrid!r}")
    first, planes = _bispec.slab_layout(int(ngrid), comm)
    n = int(ngrid)
    return SlabLayout(ngrid=n, first_plane=first, planes=planes, shape=(planes, n, n))


class Mesh:
    """Particles assigned to a mesh by ``bispec.paint``: this rank's slab of the density contrast
    delta = rho/rho_mean - 1 of the deposit (and of the deposit shifted by half a cell along every
    axis, when interlaced), before any Fourier transform, with what the measurement needs of the
    particles (their number and weight sums: the shot noise).

    ``measure(mesh=m, ...)`` measures it without assigning again, to the bit as
    ``measure(positions=..., mas=m.mas, interlace=m.interlace)`` on the same particles; it copies the
    slab(s) for its transforms and leaves the mesh as it is, so one mesh serves any number of
    measurements (other dk, multipoles, bispectrum=False, ...).

    Attributes: ``box``, ``ngrid``, ``mas``, ``interlace``, ``n_particles`` (over every rank),
    ``weight_sums`` (sum w, sum w^2, sum w^3; each N without weights), ``layout`` (this rank's
    SlabLayout), ``delta`` (read-only numpy view (planes, ngrid, ngrid) of this rank's slab),
    ``delta_interlaced`` (the same for the shifted deposit, or None). Memory per rank: one slab of
    8 ngrid^2 (ngrid + 2) / n_ranks bytes, two when interlaced; each measure() holds as many again.
    """

    def __init__(self, native):
        self._native = native
        self.box = native.box
        self.ngrid = native.ngrid
        self.mas = native.mas
        self.interlace = native.interlaced
        self.n_particles = native.n_particles
        self.weight_sums = native.weight_sums
        n = self.ngrid
        self.layout = SlabLayout(ngrid=n, first_plane=native.first_plane, planes=native.planes,
                                 shape=(native.planes, n, n))

    @property
    def delta(self) -> np.ndarray:
        """This rank's x-planes of the deposit's density contrast, (planes, ngrid, ngrid), read-only."""
        return self._native.plain

    @property
    def delta_interlaced(self) -> Optional[np.ndarray]:
        """The same for the deposit shifted by half a cell along x, y and z (None unless interlaced)."""
        return self._native.shifted

    def __repr__(self):
        return (f"<bispec.Mesh {self.ngrid}^3 {self.mas}{', interlaced' if self.interlace else ''}: "
                f"{self.n_particles} particles, box {self.box} Mpc/h; this rank's x-planes "
                f"{self.layout.first_plane}..{self.layout.first_plane + self.layout.planes - 1}>")


def paint(positions: np.ndarray,
          box: float,
          ngrid: int,
          mas: str = "cic",
          interlace: bool = False,
          weights: Optional[np.ndarray] = None,
          *,
          threads: int = 0,
          comm=None,
          quiet: bool = True) -> Mesh:
    """Assigns this rank's particles to an ngrid^3 mesh, as ``measure(positions=...)`` does, and
    keeps the mesh for ``measure(mesh=...)``.

    positions: (N, 3) array of this rank's particles in Mpc/h (float32 or float64; others are
        converted), wrapped into [0, box). weights: optional (N,) weights (shot noise from
        (sum w)^2/sum w^2, as measure). box: the box side in Mpc/h. ngrid: cells per side, even.
    mas: "ngp", "cic", "tsc" or "pcs". interlace: also the deposit shifted by half a cell (the
        interlaced measurement). threads: per rank (0: the cores this rank may use).
    comm: an mpi4py communicator (default MPI_COMM_WORLD); each rank passes its own particles and
        holds its own slab. Measure the mesh with the same comm. quiet: the log when False.

    Returns a Mesh. Bad values or arrays raise ValueError (the program's message), on every rank.
    """
    pairs = option_pairs(dict(ngrid=ngrid, mas=mas, interlace=interlace, threads=threads, quiet=quiet), set(), "")
    positions = floating(positions, "positions")
    if weights is not None:
        weights = floating(weights, "weights")
    return Mesh(_bispec.paint(positions, weights, float(box), pairs, comm))
