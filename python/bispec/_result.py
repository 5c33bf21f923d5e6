"""bispec.measure, bispec.read and the Result they return."""
import inspect
from typing import Optional, Sequence, Union

import numpy as np

from . import _bispec
from ._mesh import Mesh
from ._options import floating as _floating, option_pairs, option_text, refusal


class Result:
    """A measurement (``kind == "measurement"``) or a combined suite (``kind == "combined"``).

    ``groups`` holds every spectrum of the output file by its group's name, each a dict of numpy
    arrays named as the file's columns: ``power`` and ``bispectrum`` for one input (and
    ``power_los_x`` ... with ``rsd_axis="all"``), ``power_AA``, ``power_AB``, ``bispectrum_AAB`` ...
    for several. For one input ``power`` and ``bispectrum`` are those two groups (``k_lo k_hi
    k_center k_eff P n_modes``; ``i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P_k1
    P_k2 P_k3 var_gauss``, with ``multipoles=``: ``P0 P2 P4`` (``P6``) and ``B0_1 B2_1 ...`` with their ``_shot``
    and ``_var_gauss``; for a combined file ``NAME_mean``/``NAME_err``). ``attrs`` holds the root
    attributes (with several inputs also ``input_A``, ``mas_B``, ... and ``combinations``),
    ``options`` (measurements) every option as used.

    A measurement of the power spectra alone (``measure(..., bispectrum=False)``, ``bispec measure
    --no-bispectrum``) has only the power groups, and ``attrs["bispectrum_measured"] == 0``;
    ``bispectrum`` then raises ValueError saying so (it is never an empty table).
    """

    def __init__(self, native, kind):
        self._native = native
        self.kind = kind
        self.attrs = native.attrs
        if kind == "measurement":
            self.groups = native.groups
            self.options = native.options
        else:
            self.groups = {"power": native.power, "bispectrum": native.bispectrum}
            self.options = {}

    def _one(self, name):
        if name.startswith("bispectrum") and self.attrs.get("bispectrum_measured", 1) == 0:
            raise ValueError(f"{name}: not measured (bispectrum=False, or bispec measure --no-bispectrum); "
                             f"this result holds the power spectra only: {', '.join(self.groups)}")
        if name not in self.groups:
            raise ValueError(f"{name}: this measurement has several inputs; its spectra are "
                             f"Result.groups[...]: {', '.join(self.groups)}")
        return self.groups[name]

    @property
    def power(self):
        """The group ``power`` (one input); with several inputs see ``groups``."""
        return self._one("power")

    @property
    def bispectrum(self):
        """The group ``bispectrum`` (one input); with several inputs see ``groups``."""
        return self._one("bispectrum")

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
        sizes = ", ".join(f"{name} {len(next(iter(columns.values()), []))}" for name, columns in self.groups.items())
        return (f"<bispec.Result {self.kind}: {sizes} rows; box {a['box_size']} Mpc/h, ngrid {a['ngrid']}>")


_AXES = ("x", "y", "z")


def _axis(value, name, every=False):
    """x, y, z (or 0, 1, 2; with `every` also "all") as the program's axis name."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= value <= 2:
        return _AXES[value]
    if isinstance(value, str) and (value.lower() in _AXES or (every and value.lower() == "all")):
        return value.lower()
    allowed = '"x", "y", "z", 0, 1, 2' + (', "all"' if every else "")
    raise ValueError(f"{name}: {value!r} is not an axis; one of {allowed}")


def _fields(value, name):
    """A list of arrays for several fields, or None for one."""
    if isinstance(value, (list, tuple)):
        if not 2 <= len(value) <= 3:
            raise ValueError(f"{name}: several fields are 2 or 3 arrays, got {len(value)}")
        return list(value)
    return None


def _per_field(value, name, n):
    """[value for field A, B, ...] of a per-field setting given once or as a list of n."""
    if isinstance(value, (list, tuple)):
        if n == 1 or len(value) != n:
            raise ValueError(f"{name}: one value per field; {len(value)} given for {n} field(s)")
        return list(value)
    return [value] * n


def _per_field_arrays(value, name, n):
    """[array or None per field] of weights= or velocities=: with several fields a list of n."""
    if value is None:
        return [None] * n
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"{name}: with {n} fields pass a list of {n} arrays (None for a field without)")
    return _per_field(value, name, n)


def _refuse_bispectrum_settings(**settings):
    """ValueError naming the first keyword that shapes only the bispectrum and asks for more than its
    default, with bispectrum=False (as the program refuses them with --no-bispectrum)."""
    defaults = dict(open_triangles=False, allow_aliasing=False, kmax=0.0, combinations=None, precision="single",
                    shell_grid="auto")
    for name, value in settings.items():
        if value != defaults[name]:
            raise ValueError(f"{name}: shapes the bispectrum only; not with bispectrum=False (the power spectra "
                             "alone)")


def _refuse_unusable(mesh, several, n, *, weights, velocities, velocity_units, rsd_axis, omega_m, interlace,
                     deconvolve, mesh_kind, multipoles, los, combinations):
    """ValueError naming the first keyword that these inputs (a mesh or particles, one field or
    `several`) cannot use, and what to pass instead."""
    def unused(name, why):
        raise ValueError(f"{name}: {why}")

    if mesh:
        for name, value, why in (
                ("weights", weights, "only with positions= (a mesh holds its weights already)"),
                ("velocities", velocities, "only with positions= (a redshift-space mesh is measured with "
                                           "multipoles= and los=)"),
                ("rsd_axis", rsd_axis, "moves particles; measure a redshift-space mesh with multipoles= and los="),
                ("deconvolve", deconvolve, "on a mesh, mas= names the window it was painted with, and the mesh is "
                                           "deconvolved by it; pass mas= (or nothing for a mesh measured as given)")):
            if value is not None:
                unused(name, why)
        if any(_per_field(interlace, "interlace", n)):
            unused("interlace", "a mesh is measured as given; interlace when painting it, or pass the particles "
                                "as positions= with interlace=True")
    elif mesh_kind != "delta":
        unused("mesh_kind", "only with delta= (particles are counted, not read as a density)")
    if velocities is None:
        if rsd_axis is not None:
            unused("rsd_axis", "needs the particles' velocities=")
        if velocity_units != "u":
            unused("velocity_units", "describes velocities=; none were given")
    elif rsd_axis is None:
        unused("velocities", "used only to move the particles into redshift space; pass rsd_axis= with them")
    if omega_m is not None and rsd_axis is None:
        unused("omega_m", "gives H(a) for the redshift-space shift; pass rsd_axis= and velocities= with it")
    if velocity_units not in ("u", "km/s"):
        unused("velocity_units", f"{velocity_units!r} is not one of \"u\" (Gadget's a^(1/2) dx/dt) and "
                                 "\"km/s\" (peculiar velocities)")
    if los is not None and multipoles is None:
        unused("los", "is the line of sight of multipoles=; pass multipoles=(0, 2) with it (rsd_axis= moves "
                      "the particles)")
    if not several and combinations is not None:
        unused("combinations", "chooses among the bispectra of several fields; pass positions=[pA, pB] "
                               "(or delta=[dA, dB])")
    if several and rsd_axis == "all":
        unused("rsd_axis", "all measures one field; call measure() for each of the fields")


def _option_pairs(mesh, n, options, per_field):
    """The command line's (name, value) pairs of measure()'s keywords: `options` once, `per_field`
    (mas, interlace, shot_noise) once or as lists of one value per field (--mas2 ...)."""
    options = dict(options)
    if mesh:
        # Pylians' convention: a mesh painted with a window (mas=) is deconvolved by it.
        options["deconvolve"] = True if per_field["mas"] is not None else None
    else:
        del options["mesh_kind"]
    if options["rsd_axis"] is not None:
        options["rsd_axis"] = _axis(options["rsd_axis"], "rsd_axis", every=True)
    multipoles = options["multipoles"]
    if multipoles is not None and not isinstance(multipoles, str):
        options["multipoles"] = [multipoles] if isinstance(multipoles, (int, np.integer)) else list(multipoles)
    if options["los"] is not None:
        options["los"] = _axis(options["los"], "los")
    pairs = option_pairs(options, set(), "")
    # Input A's setting as the option, B's and C's (--mas2 ...) only when given as lists.
    for key, value in per_field.items():
        if mesh and key == "interlace":
            continue
        name = key.replace("_", "-")
        values = _per_field(value, key, n)
        for k, v in enumerate(values if isinstance(value, (list, tuple)) else values[:1]):
            if v is not None:
                pairs.append((name + (str(k + 1) if k else ""), option_text(v)))
    return pairs


def _painted_settings(mesh, box, ngrid, mas, interlace, weights, mesh_kind):
    """box, ngrid, mas and interlace of measure(mesh=) (a Mesh, or a list of 2 or 3): the meshes',
    ValueError naming a keyword that says otherwise or that a painted mesh cannot use."""
    meshes = _fields(mesh, "mesh") or [mesh]
    for m in meshes:
        if not isinstance(m, Mesh):
            raise ValueError(f"mesh: a bispec.paint Mesh, got {type(m).__name__} (an array is delta=)")
    first = meshes[0]
    for m in meshes[1:]:
        if (m.box, m.ngrid) != (first.box, first.ngrid):
            raise ValueError(f"mesh: every mesh on one grid in one box; painted with ngrid {m.ngrid}, box {m.box} "
                             f"and ngrid {first.ngrid}, box {first.box}")
    n = len(meshes)
    painted_mas = [m.mas for m in meshes]
    shown = painted_mas if n > 1 else painted_mas[0]
    for name, given, value in (("box", box, first.box), ("ngrid", ngrid, first.ngrid)):
        if given is not None and given != value:
            raise ValueError(f"{name}: the mesh was painted with {name}={value!r}, not {given!r}; "
                             "leave it out (or paint again)")
    if mas is not None:
        given = _per_field(mas, "mas", n) if isinstance(mas, (list, tuple)) else [mas] * n
        if [v.lower() if isinstance(v, str) else v for v in given] != painted_mas:
            raise ValueError(f"mas: the mesh was painted with mas={shown!r}, not {mas!r}; leave it out (or paint "
                             "again)")
    asked = _per_field(interlace, "interlace", n) if isinstance(interlace, (list, tuple)) else [interlace] * n
    for m, wanted in zip(meshes, asked):
        if wanted and not m.interlace:
            raise ValueError("interlace: the mesh was painted without interlacing; paint(..., interlace=True)")
    if weights is not None:
        raise ValueError("weights: pass them to bispec.paint (the mesh holds them already)")
    if mesh_kind != "delta":
        raise ValueError("mesh_kind: only with delta= (a painted mesh holds particles' deposits)")
    if n == 1:
        return first.box, first.ngrid, first.mas, first.interlace
    return first.box, first.ngrid, painted_mas, [m.interlace for m in meshes]


def measure(positions: Union[np.ndarray, Sequence[np.ndarray], None] = None,
            box: Optional[float] = None,
            ngrid: Optional[int] = None,
            weights: Union[np.ndarray, Sequence[Optional[np.ndarray]], None] = None,
            *,
            delta: Union[np.ndarray, Sequence[np.ndarray], None] = None,
            mesh: Optional[Mesh] = None,
            velocities: Union[np.ndarray, Sequence[Optional[np.ndarray]], None] = None,
            velocity_units: str = "u",
            rsd_axis: Union[str, int, None] = None,
            omega_m: Optional[float] = None,
            mas: Union[str, Sequence[str], None] = None,
            interlace: Union[bool, Sequence[bool]] = False,
            deconvolve: Optional[bool] = None,
            mesh_kind: str = "delta",
            dk: float = 3.0,
            kmin: float = 0.0,
            kmax: float = 0.0,
            open_triangles: bool = False,
            allow_aliasing: bool = False,
            shot_noise: Union[str, Sequence[str]] = "auto",
            multipoles: Optional[Sequence[int]] = None,
            los: Union[str, int, None] = None,
            combinations: Union[str, Sequence[str], None] = None,
            redshift: float = 0.0,
            fnl: Optional[float] = None,
            seed: Optional[int] = None,
            fields_made_by: Optional[str] = None,
            precision: str = "single",
            shell_grid: str = "auto",
            threads: int = 0,
            cache_dir: Optional[str] = None,
            memory_budget: float = 0.0,
            bispectrum: bool = True,
            comm=None,
            quiet: bool = True,
            **program_options) -> Result:
    """Power spectrum and bispectrum of particles or of a mesh, as ``bispec measure``.

    bispectrum=False measures the power spectra alone (P, and P_ell with multipoles=, every cross P
    of several fields), as ``bispec measure --no-bispectrum``: no triangle counts, shell fields or
    triangle cache. The Result then has only the power groups, and ``Result.bispectrum`` raises
    ValueError. open_triangles, allow_aliasing, kmax, combinations, precision and shell_grid shape
    the bispectrum only and raise ValueError with it unless left at their defaults.

    Inputs (exactly one of positions, delta and mesh):
      positions: (N, 3) array of this rank's particles in Mpc/h (float32 or float64; others are
          converted), wrapped into [0, box). Needs ``ngrid`` (FFT cells per side, even). A list of 2
          or 3 such arrays measures every auto- and cross-spectrum of the fields (``power_AB``,
          ``bispectrum_AAB``, ... in ``Result.groups``), as ``--input2``/``--input3`` on files.
      weights: optional (N,) weights (the masses of a Gadget snapshot); shot noise from
          (sum w)^2/sum w^2. With several fields a list, None for an unweighted one.
      delta: an (N, N, N) mesh of the density contrast in C order (of the density with
          ``mesh_kind="density"``), the whole mesh on every rank, or on each rank its own slab
          (local_n, N, N) of ``bispec.slab_layout(N, comm)``; or a list of 2 or 3 meshes.
      mesh: a ``bispec.paint`` Mesh (this rank's slab of particles assigned already): measured as
          ``positions=`` with the mesh's mas and interlacing, to the bit, without assigning again;
          the mesh is copied, not changed. box, ngrid, mas, interlace default to the mesh's
          (ValueError if given otherwise); weights, velocities, rsd_axis are the paint's business.
      box: the box side in Mpc/h (required). redshift: recorded in ``attrs``; with ``rsd_axis``
          also the epoch of the velocities.

    Redshift space (particles):
      velocities: (N, 3) velocities, in Gadget's convention u = a^{1/2} dx/dt (km/s; what a Gadget
          snapshot stores) with ``velocity_units="u"``, or peculiar velocities in km/s with
          ``velocity_units="km/s"``. rsd_axis: "x", "y", "z" or 0, 1, 2 (or "all": x, y and z in
          turn, averaged): each particle is moved along it by v_pec / (a H) before assignment, as
          ``bispec measure --rsd-axis``. omega_m: Omega_m of the flat cosmology giving H(a)
          (default: the program's, as for a snapshot without Omega0 in its header).
      multipoles: e.g. (0, 2, 4): also P_ell and B_ell about the line of sight ``los`` ("x", "y",
          "z" or 0, 1, 2; default: rsd_axis, else z).

    Assignment and binning:
      mas: "ngp", "cic", "tsc" or "pcs". Particles: the assignment (default "cic"), deconvolved
          unless ``deconvolve=False``. A mesh: the window it was painted with, deconvolved (as
          Pylians' ``Pk(delta, BoxSize, axis, MAS)``); without mas a mesh is measured as given.
      interlace: interlaced second assignment (particles). mesh_kind: "delta" or "density".
      dk: bin width in units of k_f; kmin, kmax in h/Mpc (0: dk k_f/2 and the largest edge
          <= N k_f/3); open_triangles; allow_aliasing. shot_noise: "auto", "poisson" or "none".
      With several fields mas, interlace and shot_noise may be lists, one value per field, and
      combinations (e.g. "AAB,ABB" or ["AAB", "ABB"]) chooses the bispectra (default: every one).

    Labels and performance: fnl, seed, fields_made_by label the result; precision "single" or
    "double" (shell fields), shell_grid "auto" or "full", threads (0: the cores this rank may use),
    cache_dir (triangle counts; "none": no cache), memory_budget (GB per rank, 0: no limit);
    bispectrum (default True; False: the power spectra alone, see above).
    comm: an mpi4py communicator (default: MPI_COMM_WORLD, one process without mpirun).
    quiet: the program's log on stdout when False.

    Options of ``bispec measure`` about files (input2=, mass_min=, catalog=, shapes=, output=, ...)
    and any keyword the chosen inputs cannot use raise ValueError saying what to pass instead;
    other unknown keywords raise TypeError. Returns a Result. Raises ValueError with the program's
    one-line message for a bad value or input.
    """
    if program_options:
        key = next(iter(program_options))
        raise refusal(key, list(inspect.signature(measure).parameters)[:-1])
    if mesh is not None:
        if positions is not None or delta is not None:
            raise ValueError("give exactly one of positions= and delta= (or mesh=, a bispec.paint Mesh)")
        box, ngrid, mas, interlace = _painted_settings(mesh, box, ngrid, mas, interlace, weights, mesh_kind)
        positions = list(mesh) if isinstance(mesh, (list, tuple)) else mesh
    if box is None:
        raise ValueError("box: required (the box side in Mpc/h)")
    if (positions is None) == (delta is None):
        raise ValueError("give exactly one of positions= and delta= (or mesh=, a bispec.paint Mesh)")
    several = _fields(positions if delta is None else delta, "positions" if delta is None else "delta")
    n = len(several) if several else 1
    on_mesh = delta is not None
    if not bispectrum:
        _refuse_bispectrum_settings(open_triangles=open_triangles, allow_aliasing=allow_aliasing, kmax=kmax,
                                    combinations=combinations, precision=precision, shell_grid=shell_grid)
    _refuse_unusable(on_mesh, several is not None, n, weights=weights, velocities=velocities,
                     velocity_units=velocity_units, rsd_axis=rsd_axis, omega_m=omega_m, interlace=interlace,
                     deconvolve=deconvolve, mesh_kind=mesh_kind, multipoles=multipoles, los=los,
                     combinations=combinations)
    pairs = _option_pairs(on_mesh, n, dict(
        ngrid=ngrid, dk=dk, kmin=kmin, kmax=kmax, open_triangles=open_triangles, allow_aliasing=allow_aliasing,
        fnl=fnl, seed=seed, fields_made_by=fields_made_by, precision=precision, shell_grid=shell_grid,
        threads=threads, cache_dir=cache_dir, memory_budget=memory_budget, quiet=quiet, mesh_kind=mesh_kind,
        deconvolve=deconvolve, rsd_axis=rsd_axis, multipoles=multipoles, los=los, combinations=combinations),
        dict(mas=mas, interlace=interlace, shot_noise=shot_noise))
    if not bispectrum:
        pairs.append(("no-bispectrum", "true"))

    def moving(v, name):
        if v is None:
            return None
        v = _floating(v, name)
        if velocity_units == "km/s":  # Gadget's u = v_pec / a^(1/2), a = 1/(1 + z)
            v = np.ascontiguousarray(v * np.sqrt(1.0 + float(redshift)))
        return v

    omega = None if omega_m is None else float(omega_m)
    if several is None:
        if mesh is not None:
            native = _bispec.measure_painted(mesh._native, pairs, comm)
        elif not on_mesh:
            positions = _floating(positions, "positions")
            if weights is not None:
                weights = _floating(weights, "weights")
            native = _bispec.measure_positions(positions, weights, moving(velocities, "velocities"), float(box),
                                               pairs, float(redshift), omega, comm)
        else:
            native = _bispec.measure_delta(_floating(delta, "delta"), float(box), pairs, float(redshift), comm)
        return Result(native, "measurement")

    label = "delta" if on_mesh else "positions"
    pairs += [("input" + (str(k + 1) if k else ""), f"{label}[{k}]") for k in range(n)]
    if mesh is not None:
        native = _bispec.measure_painted_several([m._native for m in several], pairs, comm)
    elif on_mesh:
        arrays = [_floating(a, f"{label}[{k}]") for k, a in enumerate(several)]
        native = _bispec.measure_several([], [], [], arrays, float(box), pairs, float(redshift), omega, comm)
    else:
        arrays = [_floating(a, f"{label}[{k}]") for k, a in enumerate(several)]
        w = [None if x is None else _floating(x, f"weights[{k}]")
             for k, x in enumerate(_per_field_arrays(weights, "weights", n))]
        v = [moving(x, f"velocities[{k}]") for k, x in enumerate(_per_field_arrays(velocities, "velocities", n))]
        native = _bispec.measure_several(arrays, w, v, [], float(box), pairs, float(redshift), omega, comm)
    return Result(native, "measurement")


def read(path):
    """Reads any ``bispec measure`` or ``bispec combine`` HDF5 output into a Result: every group of
    a measurement (one input's, several inputs' cross-spectra, each line of sight's) in
    ``Result.groups``."""
    path = str(path)
    if _bispec.file_kind(path) == "combined":
        return Result(_bispec.read_combined(path), "combined")
    return Result(_bispec.read_measurement(path), "measurement")
