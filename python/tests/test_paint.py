"""bispec.paint and measure(mesh=): a painted mesh measures to the bit as the particles it was painted
from (cic and tsc, with and without interlacing, weighted), again and again with other options,
without being changed; keywords a painted mesh cannot use raise ValueError."""
import numpy as np
import pytest

import bispec
from conftest import assert_same_bits

BOX = 300.0
N = 16


def particles():
    rng = np.random.default_rng(11)
    return rng.uniform(-5, BOX + 5, size=(3000, 3)), rng.uniform(0.5, 2.0, size=3000)


def assert_same_result(a, b):
    assert sorted(a.groups) == sorted(b.groups)
    for name, columns in a.groups.items():
        assert sorted(columns) == sorted(b.groups[name])
        for column, values in columns.items():
            assert_same_bits(b.groups[name][column], values, f"{name}/{column}")
    assert a.attrs == b.attrs
    assert a.options == b.options


@pytest.mark.parametrize("mas", ["cic", "tsc"])
@pytest.mark.parametrize("interlace", [False, True])
def test_painted_equals_particles(mas, interlace):
    pos, w = particles()
    weights = w if mas == "tsc" else None
    common = dict(dk=1, cache_dir="none", precision="double")
    mesh = bispec.paint(pos, BOX, N, mas=mas, interlace=interlace, weights=weights)
    assert (mesh.mas, mesh.interlace, mesh.ngrid, mesh.box, mesh.n_particles) == (mas, interlace, N, BOX, len(pos))
    direct = bispec.measure(positions=pos, weights=weights, box=BOX, ngrid=N, mas=mas, interlace=interlace, **common)
    painted = bispec.measure(mesh=mesh, **common)
    assert_same_result(direct, painted)
    assert painted.attrs["shot_noise"] == direct.attrs["shot_noise"] > 0


def test_one_mesh_many_measurements():
    pos, w = particles()
    mesh = bispec.paint(pos, BOX, N, mas="tsc", interlace=True, weights=w)
    before = (mesh.delta.copy(), mesh.delta_interlaced.copy())
    particle_keywords = dict(positions=pos, weights=w, box=BOX, ngrid=N, mas="tsc", interlace=True)
    for options in (dict(dk=1), dict(dk=2, multipoles=(0, 2), los="x"), dict(dk=1, bispectrum=False),
                    dict(dk=1, deconvolve=False, shot_noise="none")):
        options["cache_dir"] = "none"
        assert_same_result(bispec.measure(**particle_keywords, **options), bispec.measure(mesh=mesh, **options))
    # Measuring neither consumed nor changed the mesh.
    assert_same_bits(mesh.delta, before[0], "delta")
    assert_same_bits(mesh.delta_interlaced, before[1], "delta_interlaced")


def test_mesh_views():
    pos, _ = particles()
    mesh = bispec.paint(pos, BOX, N, mas="cic")
    assert mesh.delta.shape == (N, N, N) and mesh.delta_interlaced is None
    assert abs(mesh.delta.mean()) < 1e-12  # a density contrast
    assert mesh.layout == bispec.slab_layout(N)
    with pytest.raises(ValueError):
        mesh.delta[0, 0, 0] = 1.0
    # The deposit as a whole mesh measures as the particles without deconvolution.
    as_delta = bispec.measure(delta=np.array(mesh.delta), box=BOX, dk=1, cache_dir="none")
    painted = bispec.measure(mesh=mesh, dk=1, cache_dir="none", deconvolve=False, shot_noise="none")
    np.testing.assert_allclose(as_delta.power["P"], painted.power["P"], rtol=1e-12)


def test_painted_cross_spectra_equal_particles():
    pos, w = particles()
    other = np.mod(pos[:2000] + 3.0, BOX)
    a = bispec.paint(pos, BOX, N, mas="tsc", interlace=True, weights=w)
    b = bispec.paint(other, BOX, N, mas="cic")
    options = dict(dk=1, cache_dir="none", combinations="AAB,ABB", shot_noise=["poisson", "none"])
    direct = bispec.measure(positions=[pos, other], weights=[w, None], box=BOX, ngrid=N, mas=["tsc", "cic"],
                            interlace=[True, False], **options)
    painted = bispec.measure(mesh=[a, b], **options)
    assert "bispectrum_ABB" in painted.groups and painted.attrs["n_particles_B"] == len(other)
    assert_same_result(direct, painted)
    power = bispec.measure(mesh=(a, b), dk=1, bispectrum=False, mas=["TSC", "cic"])
    assert_same_bits(power.groups["power_AB"]["P"], direct.groups["power_AB"]["P"], "power_AB/P")
    with pytest.raises(ValueError, match="every mesh on one grid"):
        bispec.measure(mesh=[a, bispec.paint(other, BOX, 2 * N)])
    with pytest.raises(ValueError, match="mas: the mesh was painted with mas=\\['tsc', 'cic'\\]"):
        bispec.measure(mesh=[a, b], mas="tsc")


def test_painted_refusals():
    pos, w = particles()
    mesh = bispec.paint(pos, BOX, N, mas="cic")
    for keywords, pattern in ((dict(mas="tsc"), "mas: the mesh was painted with mas='cic'"),
                              (dict(ngrid=32), "ngrid: the mesh was painted"),
                              (dict(box=100.0), "box: the mesh was painted"),
                              (dict(interlace=True), "interlace: the mesh was painted without"),
                              (dict(weights=w), "weights: pass them to bispec.paint"),
                              (dict(positions=pos), "exactly one of"),
                              (dict(rsd_axis="z", velocities=pos), "painted already")):
        with pytest.raises(ValueError, match=pattern):
            bispec.measure(mesh=mesh, **keywords)
    with pytest.raises(ValueError, match="mesh: a bispec.paint Mesh"):
        bispec.measure(mesh=np.zeros((N, N, N)), box=BOX)
    with pytest.raises(ValueError, match="--mas"):
        bispec.paint(pos, BOX, N, mas="cubic")
    # Equal values given again are accepted.
    assert len(bispec.measure(mesh=mesh, box=BOX, ngrid=N, mas="CIC", dk=1, cache_dir="none").power["P"]) > 0
