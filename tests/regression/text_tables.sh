#!/usr/bin/env bash
# The text tables load as they are with numpy.loadtxt (docs/conventions.md: Output file and
# Realization suites): `measure --text OUT.txt` writes OUT.txt (triangle rows) and OUT.power.txt
# (power rows), each a single table whose rows have as many fields as its `# columns:` line names,
# and each equal, column by column, to the same group of the HDF5 result (to the 11 printed
# digits); the shape-set tables of `combine` likewise against the combined file's rows.
# Usage: bash text_tables.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# numpy and h5py read the files.
if ! find_python numpy h5py; then
  echo "SKIP text_tables: no python3 with numpy and h5py (Debian: python3-h5py)"
  exit 0
fi

# A member: the demo snapshot of SNAPSHOT_SEED measured on a 32^3 mesh, labelled FNL and SEED.
member() {
  local name=$1 snapshot_seed=$2 fnl=$3 seed=$4
  "$bispec" example --particles 16 --box 200 --seed "$snapshot_seed" --output "snap$snapshot_seed" --quiet &&
    "$bispec" measure --input "snap$snapshot_seed.hdf5" --ngrid 32 --fnl "$fnl" --seed "$seed" \
      --output "$name.h5" --text "$name.txt" --quiet
}
if ! member g1 1 0 1 || ! member p1 101 100 1 || ! member g2 2 0 2 || ! member p2 102 100 2; then
  fail "could not measure the members"
  finish text_tables
fi
if ! run plain combine --output z0.h5 --quiet g1.h5 p1.h5 g2.h5 p2.h5; then
  fail "combine failed: $(cat "$work/logs/stderr")"
  finish text_tables
fi
[ -f g1.power.txt ] && pass "--text g1.txt also wrote g1.power.txt" || fail "--text g1.txt wrote no g1.power.txt"

# Each table loaded with numpy and compared with the HDF5 file it came from, column by column.
"$python" - <<'EOF' > "$work/logs/check" 2>&1
import glob, sys, warnings
import numpy as np, h5py
warnings.simplefilter("ignore", UserWarning)  # numpy's note on an empty table

failures = 0
def report(ok, what):
    global failures
    print(("PASS " if ok else "FAIL ") + what)
    failures += 0 if ok else 1

def load(path):
    names = [line.split()[2:] for line in open(path) if line.startswith("# columns:")]
    if len(names) != 1:
        raise ValueError(f"{len(names)} '# columns:' lines")
    data = np.loadtxt(path, ndmin=2)  # fails on a second table or a ragged row
    if data.size and data.shape[1] != len(names[0]):
        raise ValueError(f"{data.shape[1]} fields per row, {len(names[0])} column names")
    return names[0], data

def same(a, b):
    return np.allclose(a, b, rtol=2e-10, atol=0, equal_nan=True)

for table, group in (("g1.txt", "bispectrum"), ("g1.power.txt", "power")):
    try:
        names, data = load(table)
        with h5py.File("g1.h5") as f:
            g = f[group]
            ok = data.shape[0] == g[names[0]].shape[0] > 0 and all(same(data[:, i], g[n][:]) for i, n in enumerate(names))
        report(ok, f"{table}: {data.shape[0]} rows x {len(names)} columns load with numpy and equal /{group}")
    except Exception as e:
        report(False, f"{table}: {e}")

with h5py.File("z0.h5") as f:
    b = f["bispectrum"]
    key = {(i, j, l): r for r, (i, j, l) in enumerate(zip(b["i1"][:], b["i2"][:], b["i3"][:]))}
    sets = sorted(glob.glob("z0.*.txt"))
    report(len(sets) >= 5, f"combine wrote {len(sets)} shape-set tables")
    for table in sets:
        try:
            names, data = load(table)
            if data.size == 0:  # an empty set says why
                report(any(line.startswith("# no rows: ") for line in open(table)), f"{table}: empty, says why")
                continue
            rows = [key[tuple(int(v) for v in row[[names.index(c) for c in ("i1", "i2", "i3")]])] for row in data]
            ok = all(same(data[:, i], b[n][:][rows]) for i, n in enumerate(names) if n in b)
            report(ok, f"{table}: {data.shape[0]} rows x {len(names)} columns load with numpy and equal the combined rows")
        except Exception as e:
            report(False, f"{table}: {e}")

try:
    import pandas
    names, _ = load("g1.txt")
    frame = pandas.read_csv("g1.txt", sep=r"\s+", comment="#", header=None, names=names)
    report(frame.shape[1] == len(names), "g1.txt reads with pandas.read_csv")
except ImportError:
    print("SKIP pandas is not installed")
sys.exit(1 if failures else 0)
EOF
status=$?
cat "$work/logs/check"
[ "$status" -eq 0 ] || failures=$((failures + 1))
finish text_tables
