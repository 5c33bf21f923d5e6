"""bispec.slab_layout: meshes distributed over the ranks."""
from typing import NamedTuple, Tuple

import numpy as np

from . import _bispec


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
