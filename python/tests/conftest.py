"""Shared by the module's tests: the built program (BISPEC_EXECUTABLE, set by ctest) and helpers."""
import os
import subprocess

import h5py
import numpy as np
import pytest


@pytest.fixture(scope="session")
def program():
    path = os.environ.get("BISPEC_EXECUTABLE")
    if not path:
        pytest.fail("BISPEC_EXECUTABLE is not set (ctest sets it to the built bispec program)")
    return path


def run_program(program, *args, check=True):
    """Runs `bispec ARGS` as one process; returns the completed process."""
    result = subprocess.run([program, *map(str, args)], capture_output=True, text=True, timeout=300)
    if check and result.returncode != 0:
        raise AssertionError(f"bispec {' '.join(map(str, args))} failed:\n{result.stderr}")
    return result


def write_mesh(path, delta, box):
    """A mesh file as `bispec measure --format mesh-hdf5` reads it."""
    with h5py.File(path, "w") as f:
        f.create_dataset("delta", data=delta)
        f["delta"].attrs["BoxSize"] = box


def file_contents(path):
    """{name: (kind, value)} of every dataset and attribute in an HDF5 file."""
    out = {}
    with h5py.File(path, "r") as f:
        def add_attrs(name, obj):
            for key, value in obj.attrs.items():
                out[f"{name}@{key}"] = value
        add_attrs("/", f)

        def visit(name, obj):
            add_attrs(name, obj)
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        f.visititems(visit)
    return out


def assert_same_bits(a, b, what):
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape, f"{what}: {a.dtype}{a.shape} vs {b.dtype}{b.shape}"
    assert a.tobytes() == b.tobytes(), f"{what}: values differ"
