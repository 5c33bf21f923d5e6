"""bispec.theory against the `bispec theory` program with the same options, to the last bit."""
import h5py
import numpy as np

from bispec import theory
from conftest import assert_same_bits, run_program


def program_table(path, group):
    with h5py.File(path, "r") as f:
        return {name: f[group][name][()] for name in f[group]}, dict(f.attrs)


def test_power_equals_program(program, tmp_path):
    run_program(program, "theory", "power", "--z", "1", "--kmin", "0.01", "--kmax", "0.3", "--nk", "12",
                "--omega-m", "0.3", "--output", tmp_path / "p.h5")
    expected, attrs = program_table(tmp_path / "p.h5", "power")
    got = theory.power(z=1, kmin=0.01, kmax=0.3, nk=12, omega_m=0.3)
    assert sorted(set(got) - {"attrs"}) == sorted(expected)
    for name in expected:
        assert_same_bits(got[name], expected[name], name)
    assert got["attrs"]["sigma8"] == attrs["sigma8"]


def test_bispectrum_equals_program(program, tmp_path):
    k1 = np.array([0.05, 0.1, 0.1])
    k2 = np.array([0.05, 0.1, 0.05])
    k3 = np.array([0.05, 0.15, 0.07])
    np.savetxt(tmp_path / "tri.txt", np.column_stack([k1, k2, k3]), fmt="%.17g")
    run_program(program, "theory", "bispectrum", "--triangles", tmp_path / "tri.txt", "--z", "0", "--fnl", "100",
                "--output", tmp_path / "b.h5")
    expected, _ = program_table(tmp_path / "b.h5", "bispectrum")
    got = theory.bispectrum(k1, k2, k3, z=0, fnl=100)
    for name in expected:
        assert_same_bits(got[name], expected[name], name)


def test_bin_average_equals_program(program, tmp_path):
    # B0 averaged over the bins of a measurement (bin_average=True, --bin-average): the same column to
    # the last bit, beside B0 at the effective triangles, on the measurement's own rows.
    import bispec
    rng = np.random.default_rng(5)
    result = bispec.measure(delta=rng.standard_normal((24, 24, 24)), box=400.0)
    result.to_hdf5(tmp_path / "m.h5")
    run_program(program, "theory", "bispectrum", "--from", tmp_path / "m.h5", "--fnl", "50", "--template",
                "orthogonal", "--bin-average", "--output", tmp_path / "b.h5")
    expected, _ = program_table(tmp_path / "b.h5", "bispectrum")
    got = theory.bispectrum(measurement=result, fnl=50, template="orthogonal", bin_average=True)
    assert "B0_bin" in got and len(got["B0_bin"]) == len(result.bispectrum["i1"])
    for name in expected:
        assert_same_bits(got[name], expected[name], name)
    assert np.all(np.isfinite(got["B0_bin"])) and not np.array_equal(got["B0_bin"], got["B0"])
