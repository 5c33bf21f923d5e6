"""Perturbation-theory predictions as numpy arrays: ``bispec theory power`` and ``bispec theory
bispectrum`` with the same options (``_`` for ``-``), checked by the program's parser.

    from bispec import theory
    p = theory.power(z=0, kmin=0.01, kmax=0.3, nk=50, one_loop=True)      # p["k"], p["P_1loop"]
    b = theory.bispectrum(k1, k2, k3, z=1, fnl=100)                       # b["B_tree"]
    b = theory.bispectrum(measurement=result)                              # at its effective triangles
    b = theory.bispectrum(measurement=result, bin_average=True)            # also B0_bin, B112_bin, B_tree_bin

Each returns a dict of numpy arrays named as the program's output columns, plus ``attrs`` (a dict of
the output's attributes: the cosmology, D, f, sigma8, k_nl, ...). Cosmology options: h, omega_m,
omega_b, ns, A_phi, sigma8, T_cmb; also transfer, power_table, template, loop_resolution, kir.

MPI: with ``comm=`` (an mpi4py communicator) the ranks share the one-loop integrals and every rank
gets the table; without it each process computes the whole table alone, so that a call on any rank
of an mpirun job works by itself.
"""
import os
import tempfile

import numpy as np

from . import _bispec
from ._options import option_pairs

_REFUSED = {"output", "overwrite", "config", "from", "triangles"}


def _run(action, options, comm, extra):
    try:
        import h5py
    except ImportError as e:  # the tables come back through the program's HDF5 writer
        raise ImportError("bispec.theory needs h5py (Debian: python3-h5py)") from e
    pairs = option_pairs(options, _REFUSED, "give triangles as k1, k2, k3 or measurement=")
    root = comm is None or comm.Get_rank() == 0
    table = None
    # Every rank reads its own copy of the inputs. With comm= rank 0 writes the table, reads it and
    # shares it; without, each process computes and reads its own table in its own folder.
    with tempfile.TemporaryDirectory(prefix="bispec-theory-") as folder:
        output = os.path.join(folder, "theory.h5")
        _bispec.theory(action, pairs + extra(folder) + [("output", output)], comm)
        if root:
            with h5py.File(output, "r") as f:
                group = f[action]
                table = {name: group[name][()] for name in group}
                table["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    if comm is not None and comm.Get_size() > 1:
        table = comm.bcast(table, root=0)
    return table


def power(*, comm=None, **options):
    """Linear (and with ``one_loop=True`` one-loop) P(k) at ``nk`` log-spaced k from ``kmin`` to
    ``kmax`` (h/Mpc) at redshift ``z``: columns k, P_lin, P_nowiggle [, P22, P13, P12, P_1loop]."""
    return _run("power", options, comm, lambda folder: [])


def bispectrum(k1=None, k2=None, k3=None, *, measurement=None, comm=None, **options):
    """Tree-level B (B0, B112, B_tree, B_sc01, B_tree_nowiggle; with ``one_loop=True`` the one-loop
    terms) for triangles of sides k1, k2, k3 (h/Mpc arrays), or at the effective triangles of
    ``measurement`` (a Result or a file name of a measure/combine output; z and fnl default to its
    own; with ``bin_average=True`` also B0_bin, B112_bin and B_tree_bin, the tree level averaged over
    each of its bins' fundamental triangles)."""
    if (measurement is None) == (k1 is None):
        raise ValueError("give the triangles as k1, k2, k3 or measurement=, not both")

    def inputs(folder):
        if measurement is not None:
            if isinstance(measurement, (str, os.PathLike)):
                return [("from", os.fspath(measurement))]
            path = os.path.join(folder, "measurement.h5")
            measurement.to_hdf5(path)
            return [("from", path)]
        sides = np.column_stack([np.ravel(np.asarray(k, dtype=np.float64)) for k in (k1, k2, k3)])
        path = os.path.join(folder, "triangles.txt")
        np.savetxt(path, sides, fmt="%.17g")
        return [("triangles", path)]

    return _run("bispectrum", options, comm, inputs)
