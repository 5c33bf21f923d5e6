"""bispec: power spectrum and bispectrum of periodic boxes, from numpy arrays.

The same library as the ``bispec`` program, on data in memory::

    import numpy as np, bispec
    pos = np.random.default_rng(1).uniform(0, 1000, size=(100000, 3))
    r = bispec.measure(positions=pos, box=1000.0, ngrid=64, mas="tsc", interlace=True)
    r.power["k_eff"], r.power["P"]           # one row per k-shell
    r.bispectrum["B"], r.bispectrum["Q"]     # one row per triangle of shells
    r.attrs["shot_noise"]                    # the output file's root attributes
    r.to_hdf5("bk.h5")                       # the file `bispec measure` writes

``help(bispec.measure)`` lists every parameter (the options of ``bispec measure`` with ``_`` for
``-``: ``shot_noise="none"``, ``open_triangles=True``, ``memory_budget=2``), checked by the
program's own parser: a bad value raises ValueError with the program's one-line message. A keyword
that the inputs cannot use (``input2=``, ``mass_min=``, ``weights=`` with a mesh, ...) raises
ValueError saying what to pass instead. Lists of 2 or 3 arrays (``positions=[pA, pB]``) give the
cross-spectra, in ``Result.groups``; ``velocities=`` with ``rsd_axis=`` measure in redshift space.
``bispec.read`` reads every file ``measure`` and ``combine`` write, ``bispec.theory`` gives the
``theory`` subcommand's predictions.

MPI: without ``mpirun`` the module runs as one process (it initialises MPI itself if nobody has).
Under ``mpirun`` pass ``comm=`` an mpi4py communicator; each rank passes its own particles (or the
whole mesh, or its own slab of ``bispec.slab_layout(N, comm)``), and every rank gets the whole
result. ``bispec.paint`` assigns particles once into a Mesh that ``measure(mesh=...)`` measures
again and again. Threads per rank follow ``threads=`` (default: the cores the rank may use, as
for the program). The GIL is released while it computes.
"""
from . import _bispec
from ._mesh import Mesh, SlabLayout, paint, slab_layout
from ._result import Result, measure, read
from . import theory

__version__ = _bispec.version
__all__ = ["measure", "read", "theory", "Result", "paint", "Mesh", "slab_layout", "SlabLayout", "__version__"]
