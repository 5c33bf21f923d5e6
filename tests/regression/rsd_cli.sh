#!/usr/bin/env bash
# Bad input of `bispec measure` in redshift space (docs/conventions.md: Redshift space), as a plain
# process and at 1 and 2 ranks: an unknown --rsd-axis or --los, an odd or too large ell, --rsd-axis on
# a mesh, and files without velocities (a Gadget HDF5 snapshot, text, .npy, --columns and group
# catalogues, each with its own line saying what is missing) must end every rank
# within 20 s with one `bispec:` line naming the option or the file, and leave the run directory
# unchanged (the harness's check).
# Usage: bash rsd_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# Python with numpy and h5py writes the files.
if ! find_python numpy h5py; then
  echo "FAIL: no python3 with numpy and h5py to write the inputs (scripts/install-deps.sh installs them)"
  exit 1
fi

"$python" - <<'PY'
import h5py
import numpy as np

rng = np.random.default_rng(3)
n = 2000
pos = rng.uniform(0, 100, size=(n, 3))
# A Gadget HDF5 snapshot with positions only.
with h5py.File("novel.hdf5", "w") as f:
    h = f.create_group("Header")
    h.attrs["BoxSize"] = 100.0
    h.attrs["Redshift"] = 1.0
    h.attrs["NumFilesPerSnapshot"] = np.int32(1)
    h.attrs["NumPart_ThisFile"] = np.array([0, n, 0, 0, 0, 0], np.uint32)
    h.attrs["NumPart_Total"] = np.array([0, n, 0, 0, 0, 0], np.uint32)
    h.attrs["MassTable"] = np.array([0, 1.0, 0, 0, 0, 0])
    f.create_group("PartType1")["Coordinates"] = pos
# A mesh of delta.
with h5py.File("mesh.h5", "w") as f:
    d = f.create_dataset("delta", data=rng.normal(size=(16, 16, 16)))
    d.attrs["BoxSize"] = 100.0
# A text catalogue of positions.
np.savetxt("halos.txt", pos, header="x y z")
# The same as .npy, as an HDF5 catalogue of named datasets, and as a Gadget-4 FOF catalogue, all
# without velocities.
np.save("halos.npy", pos)
with h5py.File("halos.hdf5", "w") as f:
    f["Pos"] = pos
    f.attrs["BoxSize"] = 100.0
with h5py.File("fof_tab_002.hdf5", "w") as f:
    h = f.create_group("Header")
    h.attrs["BoxSize"] = 100.0
    h.attrs["Redshift"] = 0.5
    h.attrs["Ngroups_ThisFile"] = np.int64(n)
    h.attrs["Ngroups_Total"] = np.int64(n)
    f.create_group("Group")["GroupPos"] = pos.astype(np.float32)
PY

for launch in plain 1 2; do
  check "$launch" "unknown --rsd-axis" "--rsd-axis" \
    --input novel.hdf5 --ngrid 16 --output bk.h5 --rsd-axis w
  check "$launch" "unknown --los" "--los" \
    --input mesh.h5 --output bk.h5 --multipoles 0,2 --los up
  check "$launch" "odd ell" "--multipoles" \
    --input mesh.h5 --output bk.h5 --multipoles 0,3
  check "$launch" "ell above 6" "--multipoles" \
    --input mesh.h5 --output bk.h5 --multipoles 0,2,4,6,8
  check "$launch" "--rsd-axis on a mesh" "mesh.h5: is a mesh" \
    --input mesh.h5 --output bk.h5 --rsd-axis z --multipoles 2
  check "$launch" "snapshot without velocities" "novel.hdf5" \
    --input novel.hdf5 --ngrid 16 --output bk.h5 --rsd-axis x
  check "$launch" "text catalogue without velocities" "halos.txt" \
    --input halos.txt --box 100 --ngrid 16 --output bk.h5 --rsd-axis y
  check "$launch" "text catalogue without velocity columns" "halos.txt: no velocity columns (3 columns, x y z)" \
    --input halos.txt --box 100 --ngrid 16 --output bk.h5 --rsd-axis x
  check "$launch" ".npy catalogue" "halos.npy: a .npy table holds positions" \
    --input halos.npy --box 100 --ngrid 16 --output bk.h5 --rsd-axis x
  check "$launch" "--columns without velocity=" "halos.hdf5: no velocity column: give --columns velocity=NAME" \
    --input halos.hdf5 --columns position=Pos --ngrid 16 --output bk.h5 --rsd-axis z
  check "$launch" "group catalogue without GroupVel" "fof_tab_002.hdf5: has no Group/GroupVel" \
    --input fof_tab_002.hdf5 --ngrid 16 --output bk.h5 --rsd-axis y
  check "$launch" "--rsd-axis all on a mesh" "mesh.h5: is a mesh" \
    --input mesh.h5 --output bk.h5 --rsd-axis all
  check "$launch" "--rsd-axis all without velocities" "novel.hdf5" \
    --input novel.hdf5 --ngrid 16 --output bk.h5 --rsd-axis all --multipoles 0,2
  check "$launch" "--rsd-axis all with --los" "--los" \
    --input novel.hdf5 --ngrid 16 --output bk.h5 --rsd-axis all --los x
  check "$launch" "--rsd-axis all with two inputs" "--rsd-axis" \
    --input novel.hdf5 --input2 halos.txt --box 100 --ngrid 16 --output bk.h5 --rsd-axis all
done

finish rsd_cli
