"""bispec.slab_layout and delta= as a rank's slab, at one process (python/tests/mpi/test_slabs.py has
2 ranks): the layout is the whole mesh, and delta= of neither shape raises ValueError naming both."""
import numpy as np
import pytest

import bispec

BOX = 300.0


def test_slab_layout_one_process_is_the_whole_mesh():
    layout = bispec.slab_layout(32)
    assert (layout.ngrid, layout.first_plane, layout.planes, layout.shape) == (32, 0, 32, (32, 32, 32))
    assert layout.slices == slice(0, 32)
    with pytest.raises(ValueError, match="even"):
        bispec.slab_layout(7)


def test_wrong_shape_delta_raises():
    with pytest.raises(ValueError, match=r"shape \(5, 16, 16\) is neither this rank's slab \(16, 16, 16\).*"
                                         r"nor the whole mesh \(16, 16, 16\)"):
        bispec.measure(delta=np.zeros((5, 16, 16)), box=BOX)
    with pytest.raises(ValueError, match="cube"):
        bispec.measure(delta=np.zeros((16, 16)), box=BOX)
