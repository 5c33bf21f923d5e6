"""measure(..., bispectrum=False): the power groups alone, each column bit-equal to the full run's, for
one field (with multipoles) and for several (every cross P); the program's --no-bispectrum file read
back; and the keywords that shape only the bispectrum refused with it."""
import h5py
import numpy as np
import pytest

import bispec
from conftest import assert_same_bits, run_program, write_mesh

BOX = 300.0


def assert_same_power(full, alone):
    power = [name for name in full.groups if name.startswith("power")]
    assert sorted(alone.groups) == sorted(power) and power
    for name in power:
        assert sorted(alone.groups[name]) == sorted(full.groups[name])
        for column, values in full.groups[name].items():
            assert_same_bits(alone.groups[name][column], values, f"{name}/{column}")
    assert alone.attrs["bispectrum_measured"] == 0 and full.attrs["bispectrum_measured"] == 1
    assert alone.options["no-bispectrum"] == "true"


def test_one_field_with_multipoles():
    delta = np.random.default_rng(3).normal(size=(16, 16, 16))
    keywords = dict(delta=delta, box=BOX, cache_dir="none", dk=1, multipoles=(0, 2), los="y")
    full = bispec.measure(**keywords)
    alone = bispec.measure(**keywords, bispectrum=False)
    assert "P2" in alone.power and len(alone.power["P"]) > 5
    assert_same_power(full, alone)
    with pytest.raises(ValueError, match="bispectrum: not measured .*power spectra only: power"):
        alone.bispectrum
    assert "shell_grid" not in alone.attrs


def test_several_fields():
    rng = np.random.default_rng(4)
    a = rng.uniform(0, BOX, size=(2000, 3))
    b = np.mod(a[:1500] + rng.normal(scale=5.0, size=(1500, 3)), BOX)
    keywords = dict(positions=[a, b], box=BOX, ngrid=16, mas=["tsc", "cic"], dk=1, cache_dir="none")
    full = bispec.measure(**keywords)
    alone = bispec.measure(**keywords, bispectrum=False)
    assert sorted(alone.groups) == ["power_AA", "power_AB", "power_BB"]
    assert_same_power(full, alone)
    assert "combinations" not in alone.attrs
    with pytest.raises(ValueError, match="bispectrum_AAB: not measured"):
        alone._one("bispectrum_AAB")


def test_program_file_read_back(tmp_path, program):
    delta = np.random.default_rng(5).normal(size=(16, 16, 16))
    write_mesh(tmp_path / "mesh.h5", delta, BOX)
    run_program(program, "measure", "--input", tmp_path / "mesh.h5", "--output", tmp_path / "p.h5", "--quiet",
                "--dk", "1", "--no-bispectrum", "--text", tmp_path / "p.txt")
    assert not (tmp_path / "p.txt").exists() and (tmp_path / "p.power.txt").exists()
    with h5py.File(tmp_path / "p.h5", "r") as f:
        assert sorted(f) == ["options", "power"] and f.attrs["bispectrum_measured"] == 0
    r = bispec.read(tmp_path / "p.h5")
    assert list(r.groups) == ["power"]
    mine = bispec.measure(delta=delta, box=BOX, dk=1, bispectrum=False)
    for column, values in r.power.items():
        assert_same_bits(mine.power[column], values, column)
    with pytest.raises(ValueError, match="not measured"):
        r.bispectrum


@pytest.mark.parametrize("keyword, value", [("open_triangles", True), ("kmax", 0.2), ("combinations", "AAB"),
                                            ("precision", "double"), ("shell_grid", "full")])
def test_bispectrum_keywords_refused(keyword, value):
    delta = np.zeros((8, 8, 8))
    with pytest.raises(ValueError, match=f"^{keyword}: shapes the bispectrum only; not with bispectrum=False"):
        bispec.measure(delta=delta, box=BOX, bispectrum=False, **{keyword: value})


def test_flag_as_keyword_refused():
    with pytest.raises(ValueError, match="no_bispectrum: pass bispectrum=False"):
        bispec.measure(delta=np.zeros((8, 8, 8)), box=BOX, no_bispectrum=True)


def test_every_line_of_sight():
    """rsd_axis="all": the mean P and each axis's, as the full run's, and no bispectrum groups."""
    rng = np.random.default_rng(6)
    positions = rng.uniform(0, BOX, size=(3000, 3))
    velocities = rng.normal(scale=300.0, size=(3000, 3))
    keywords = dict(positions=positions, velocities=velocities, rsd_axis="all", box=BOX, ngrid=16, dk=2,
                    redshift=0.5, multipoles=(0, 2), cache_dir="none")
    full = bispec.measure(**keywords)
    alone = bispec.measure(**keywords, bispectrum=False)
    assert sorted(alone.groups) == ["power", "power_los_x", "power_los_y", "power_los_z"]
    assert_same_power(full, alone)
    assert alone.attrs["los"] == "all"
