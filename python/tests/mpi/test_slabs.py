"""Run under mpiexec with 2 ranks (ctest's python_mpi_np2): delta= as each rank's slab of
bispec.slab_layout equals the whole mesh on every rank (at 2 ranks, to the bit) and one process on the
whole mesh; bispec.paint with each rank's own particles equals measure(positions=) at 2 ranks; a
wrong slab on one rank raises on both."""
import numpy as np
import pytest
from mpi4py import MPI

import bispec

comm = MPI.COMM_WORLD
N = 16
BOX = 300.0


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def assert_same_groups(a, b):
    assert sorted(a.groups) == sorted(b.groups)
    for name, columns in a.groups.items():
        for column, values in columns.items():
            assert same_bits(values, b.groups[name][column]), f"{name}/{column}"


def test_layout_splits_the_mesh():
    layout = bispec.slab_layout(N, comm)
    everyone = comm.allgather((layout.first_plane, layout.planes))
    assert comm.Get_size() == 2 and all(planes > 0 for _, planes in everyone)
    assert [first for first, _ in everyone] == [0, everyone[0][1]] and sum(p for _, p in everyone) == N
    assert layout.shape == (layout.planes, N, N)


def test_slabs_equal_the_whole_mesh():
    whole = np.random.default_rng(21).normal(size=(N, N, N))
    layout = bispec.slab_layout(N, comm)
    slab = np.ascontiguousarray(whole[layout.slices])
    options = dict(box=BOX, dk=1, cache_dir="none", precision="double", multipoles=(0, 2))
    from_slabs = bispec.measure(delta=slab, comm=comm, **options)
    from_whole = bispec.measure(delta=whole, comm=comm, **options)
    assert_same_groups(from_slabs, from_whole)
    one = bispec.measure(delta=whole, comm=MPI.COMM_SELF, **options)
    np.testing.assert_allclose(from_slabs.power["P"], one.power["P"], rtol=1e-12)
    np.testing.assert_array_equal(from_slabs.bispectrum["ntri"], one.bispectrum["ntri"])
    scale = np.max(np.abs(one.bispectrum["B"]))
    np.testing.assert_allclose(from_slabs.bispectrum["B"], one.bispectrum["B"], rtol=1e-10, atol=1e-12 * scale)
    # float32 slabs, and a slab on one rank with the whole mesh on the other.
    single = bispec.measure(delta=slab.astype(np.float32), comm=comm, **options)
    assert_same_groups(single, bispec.measure(delta=whole.astype(np.float32), comm=comm, **options))
    mixed = bispec.measure(delta=slab if comm.Get_rank() == 0 else whole, comm=comm, **options)
    assert_same_groups(mixed, from_whole)


def test_wrong_slab_on_one_rank_raises_on_both():
    layout = bispec.slab_layout(N, comm)
    mine = np.zeros((layout.planes + (1 if comm.Get_rank() == 1 else 0), N, N))
    with pytest.raises(ValueError, match=r"is neither this rank's slab .* nor the whole mesh \(16, 16, 16\)"):
        bispec.measure(delta=mine, box=BOX, comm=comm, cache_dir="none")
    other = np.zeros((layout.planes, N, N) if comm.Get_rank() == 0 else (layout.planes, 2 * N, 2 * N))
    with pytest.raises(ValueError, match="different sides"):
        bispec.measure(delta=other, box=BOX, comm=comm, cache_dir="none")
    assert comm.allreduce(1) == 2


def test_paint_equals_particles_at_two_ranks():
    rng = np.random.default_rng(22)
    positions, weights = rng.uniform(0, BOX, size=(4001, 3)), rng.uniform(0.5, 1.5, size=4001)
    mine = slice(comm.Get_rank(), None, 2)
    for mas, interlace in (("cic", False), ("tsc", True)):
        mesh = bispec.paint(positions[mine], BOX, N, mas=mas, interlace=interlace, weights=weights[mine], comm=comm)
        assert mesh.n_particles == len(positions) and mesh.delta.shape == bispec.slab_layout(N, comm).shape
        options = dict(dk=1, cache_dir="none", comm=comm)
        direct = bispec.measure(positions=positions[mine], weights=weights[mine], box=BOX, ngrid=N, mas=mas,
                                interlace=interlace, **options)
        painted = bispec.measure(mesh=mesh, **options)
        assert_same_groups(direct, painted)
        assert painted.attrs == direct.attrs
        power = bispec.measure(mesh=mesh, bispectrum=False, **options)
        assert same_bits(power.power["P"], direct.power["P"])


def test_painted_cross_spectra_at_two_ranks():
    rng = np.random.default_rng(24)
    a, b = rng.uniform(0, BOX, size=(3001, 3)), rng.uniform(0, BOX, size=(2000, 3))
    mine = slice(comm.Get_rank(), None, 2)
    meshes = [bispec.paint(a[mine], BOX, N, mas="pcs", comm=comm),
              bispec.paint(b[mine], BOX, N, mas="cic", interlace=True, comm=comm)]
    options = dict(dk=1, cache_dir="none", comm=comm)
    direct = bispec.measure(positions=[a[mine], b[mine]], box=BOX, ngrid=N, mas=["pcs", "cic"],
                            interlace=[False, True], **options)
    painted = bispec.measure(mesh=meshes, **options)
    assert_same_groups(direct, painted)
    assert painted.attrs == direct.attrs


def test_bad_particles_on_one_rank_raise_on_both():
    positions = np.random.default_rng(23).uniform(0, BOX, size=(100, 3))
    mine = positions[:, :2] if comm.Get_rank() == 1 else positions
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        bispec.paint(mine, BOX, N, comm=comm)
    assert comm.allreduce(1) == 2


def test_bad_particles_to_measure_on_one_rank_raise_on_both():
    rng = np.random.default_rng(24)
    positions = rng.uniform(0, BOX, size=(100, 3))
    mine = positions[:, :2] if comm.Get_rank() == 1 else positions
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        bispec.measure(positions=mine, box=BOX, ngrid=N, comm=comm, cache_dir="none")
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        bispec.measure(positions=[positions, mine], box=BOX, ngrid=N, comm=comm, cache_dir="none")
    # A non-numeric array on one rank: refused by both, not by the Python layer of one alone.
    text = positions.astype(str) if comm.Get_rank() == 1 else positions
    with pytest.raises(ValueError, match="numeric array"):
        bispec.measure(positions=text, box=BOX, ngrid=N, comm=comm, cache_dir="none")
    with pytest.raises(ValueError, match="numeric array"):
        bispec.paint(text, BOX, N, comm=comm)
    velocities = np.zeros((100 if comm.Get_rank() == 0 else 99, 3))
    with pytest.raises(ValueError, match="velocities"):
        bispec.measure(positions=positions, velocities=velocities, rsd_axis="z", box=BOX, ngrid=N, comm=comm,
                       cache_dir="none")
    assert comm.allreduce(1) == 2
