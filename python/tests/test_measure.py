"""bispec.measure on numpy arrays against the program on the same data in files: the same numbers to
the last bit, and the file Result.to_hdf5 writes equals the program's apart from the input's name."""
import h5py
import numpy as np
import pytest

import bispec
from conftest import assert_same_bits, file_contents, run_program, write_mesh

# What legitimately differs between a run on a file and one on an array: the names of the input and
# of the output (an option of the program; Result.to_hdf5 takes it as its argument).
NAMED_INPUT = {"/@input", "options@input", "options@output"}


def compare_files(cli_path, py_path):
    cli, py = file_contents(cli_path), file_contents(py_path)
    assert set(cli) == set(py)
    for name in sorted(set(cli) - NAMED_INPUT):
        assert_same_bits(cli[name], py[name], name)


def compare_result(result, cli_path):
    with h5py.File(cli_path, "r") as f:
        for group, columns in (("power", result.power), ("bispectrum", result.bispectrum)):
            assert sorted(columns) == sorted(f[group])
            for name, values in columns.items():
                assert_same_bits(values, f[group][name][()], f"{group}/{name}")
        for name, value in f.attrs.items():
            if name != "input":
                got = result.attrs[name]
                assert (got.decode() if isinstance(got, bytes) else got) == (
                    value.decode() if isinstance(value, bytes) else value), name


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_mesh_equals_program(tmp_path, program, dtype):
    rng = np.random.default_rng(7)
    delta = rng.normal(size=(16, 16, 16)).astype(dtype)
    write_mesh(tmp_path / "mesh.h5", delta, 500.0)
    run_program(program, "measure", "--input", tmp_path / "mesh.h5", "--output", tmp_path / "cli.h5",
                "--quiet", "--cache-dir", "none", "--dk", "1")
    result = bispec.measure(delta=delta, box=500.0, cache_dir="none", dk=1)
    assert result.kind == "measurement" and len(result.bispectrum["B"]) > 10
    compare_result(result, tmp_path / "cli.h5")
    result.to_hdf5(tmp_path / "py.h5")
    compare_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    # read() gives back what was written.
    again = bispec.read(tmp_path / "cli.h5")
    compare_result(again, tmp_path / "py.h5")


def test_multipoles_equal_program(tmp_path, program):
    """The redshift-space columns (P2, B2_1 ..., P6, B6_1 ..., their shot noise and variances) and the los attribute."""
    rng = np.random.default_rng(8)
    delta = rng.normal(size=(16, 16, 16))
    write_mesh(tmp_path / "mesh.h5", delta, 500.0)
    run_program(program, "measure", "--input", tmp_path / "mesh.h5", "--output", tmp_path / "cli.h5",
                "--quiet", "--cache-dir", "none", "--dk", "1", "--multipoles", "0,2,6", "--los", "x")
    result = bispec.measure(delta=delta, box=500.0, cache_dir="none", dk=1, multipoles="0,2,6", los="x")
    assert result.attrs["los"] == "x"
    assert {"P2", "P2_var_gauss", "B2_3", "B2_3_shot", "B2_3_var_gauss", "P6", "P6_var_gauss", "B6_1", "B6_3_shot",
            "B6_2_var_gauss"} <= set(result.power) | set(result.bispectrum)
    compare_result(result, tmp_path / "cli.h5")


def test_particles_equal_program(tmp_path, program):
    run_program(program, "example", "--output", tmp_path / "demo", "--particles", "24", "--quiet")
    with h5py.File(tmp_path / "demo.hdf5", "r") as f:
        positions = f["PartType1/Coordinates"][()]
        box = float(f["Header"].attrs["BoxSize"])
        assert float(f["Parameters"].attrs["UnitLength_in_cm"]) == pytest.approx(3.085678e24)
    options = ["--ngrid", "24", "--mas", "tsc", "--interlace", "--shot-noise", "poisson", "--seed", "3",
               "--fnl", "50"]
    run_program(program, "measure", "--input", tmp_path / "demo.hdf5", "--output", tmp_path / "cli.h5", "--quiet",
                "--cache-dir", "none", *options)
    result = bispec.measure(positions=positions, box=box, ngrid=24, mas="tsc", interlace=True,
                            shot_noise="poisson", seed=3, fnl=50, cache_dir="none")
    compare_result(result, tmp_path / "cli.h5")
    result.to_hdf5(tmp_path / "py.h5")
    compare_files(tmp_path / "cli.h5", tmp_path / "py.h5")


def test_weights_equal_program(tmp_path, program):
    """Per-particle masses of a Gadget-4 file and the same numbers as weights=."""
    rng = np.random.default_rng(3)
    n, box = 3000, 200.0
    positions = rng.uniform(0, box, size=(n, 3))
    masses = rng.uniform(0.5, 2.0, size=n)
    with h5py.File(tmp_path / "snap.hdf5", "w") as f:
        header = f.create_group("Header")
        header.attrs["BoxSize"] = box
        header.attrs["Redshift"] = 0.5
        header.attrs["NumPart_ThisFile"] = np.array([0, n, 0, 0, 0, 0], dtype=np.uint32)
        header.attrs["NumPart_Total"] = np.array([0, n, 0, 0, 0, 0], dtype=np.uint64)
        header.attrs["MassTable"] = np.zeros(6)
        header.attrs["NumFilesPerSnapshot"] = 1
        f.create_group("Parameters").attrs["UnitLength_in_cm"] = 3.085678e24
        part = f.create_group("PartType1")
        part["Coordinates"] = positions
        part["Masses"] = masses
    run_program(program, "measure", "--input", tmp_path / "snap.hdf5", "--output", tmp_path / "cli.h5", "--quiet",
                "--cache-dir", "none", "--ngrid", "16", "--mas", "cic")
    result = bispec.measure(positions=positions, weights=masses, box=box, ngrid=16, redshift=0.5,
                            cache_dir="none", mas="cic")
    assert result.attrs["shot_noise_mode"] == "poisson"
    assert result.attrs["shot_noise"] == pytest.approx(box**3 * np.sum(masses**2) / np.sum(masses) ** 2, rel=1e-12)
    compare_result(result, tmp_path / "cli.h5")


def test_combined_read_and_write(tmp_path, program):
    """bispec.read of a `bispec combine` output, and Result.to_hdf5 writing it back unchanged."""
    rng = np.random.default_rng(11)
    members = []
    for seed in (1, 2):
        for fnl in (0, 100):
            write_mesh(tmp_path / "m.h5", rng.normal(size=(8, 8, 8)), 300.0)
            out = tmp_path / f"s{seed}_f{fnl}.h5"
            run_program(program, "measure", "--input", tmp_path / "m.h5", "--output", out, "--quiet",
                        "--cache-dir", "none", "--seed", seed, "--fnl", fnl, "--dk", "1")
            members.append(out)
    run_program(program, "combine", "--output", tmp_path / "comb.h5", *members)
    combined = bispec.read(tmp_path / "comb.h5")
    assert combined.kind == "combined" and combined.attrs["n_realizations"] == 2
    with h5py.File(tmp_path / "comb.h5", "r") as f:
        for name, values in combined.bispectrum.items():
            assert_same_bits(values, f["bispectrum"][name][()], name)
    combined.to_hdf5(tmp_path / "again.h5")
    a, b = file_contents(tmp_path / "comb.h5"), file_contents(tmp_path / "again.h5")
    assert set(a) == set(b)
    for name in a:
        assert_same_bits(a[name], b[name], name)


def test_existing_output_is_kept(tmp_path):
    result = bispec.measure(delta=np.random.default_rng(4).normal(size=(8, 8, 8)), box=100.0, dk=1,
                            cache_dir="none")
    (tmp_path / "r.h5").write_text("keep me")
    with pytest.raises(ValueError, match="output exists \\(pass --overwrite"):
        result.to_hdf5(tmp_path / "r.h5")
    assert (tmp_path / "r.h5").read_text() == "keep me"
    result.to_hdf5(tmp_path / "r.h5", overwrite=True)
    assert bispec.read(tmp_path / "r.h5").attrs["ngrid"] == 8
