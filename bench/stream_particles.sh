#!/usr/bin/env bash
# Streamed particles: peak memory per rank and read + distribute + assign seconds per particle.
# Writes a Gadget-4-layout HDF5 snapshot of NP^3 particles (float Coordinates, PartType1) in NFILES
# pieces with numpy/h5py, a few million particles at a time (clumps on a uniform background, the
# particles in random order as an N-body code leaves them), then measures it with
# `bispec measure --ngrid N --interlace` on RANKS ranks once per setting in SETTINGS (each a quoted
# flag list, e.g. "--chunk-particles 1048576" or "--memory-budget 2"; "" is the default: one chunk up
# to 2^24 particles per rank), the settings alternated REPEAT times. Prints per run the stage lines,
# the peak memory per rank (bispec's own figure, from getrusage) and the read + distribute + assign
# seconds per particle. EXTRA holds flags for every run (default: a kmax of two bispectrum bins, so
# that the bispectrum stage stays small beside the assignment; drop it to measure whole runs).
# BOX (default 1000 Mpc/h) is the snapshot's box.
# Usage: [REPEAT=k] [EXTRA=...] [BOX=L] bench/stream_particles.sh [NP=256] [NFILES=1] [RANKS=2] [N=256] [SETTINGS...]
# BISPEC_WORK=DIR keeps the snapshot there (reused if present) instead of a fresh temporary folder;
# WRITE_ONLY=1 writes it and stops.
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-256}
nfiles=${2:-1}
ranks=${3:-2}
n=${4:-256}
shift $(($# < 4 ? $# : 4))
settings=("$@")
[ ${#settings[@]} -eq 0 ] && settings=("" "--chunk-particles 1048576")
repeat=${REPEAT:-1}
box=${BOX:-1000}
extra=${EXTRA:-"--kmax $(awk -v b=$box 'BEGIN { printf "%.6f", 2 * 3 * 2 * 3.14159265358979 / b * 1.3 }')"}
bin=${BISPEC_BIN:-build/bin/bispec}
source scripts/mpi-flags.bash
mpi_flags_for 3  # up to 3 ranks below
flags=("${mpi_flags[@]}")
if [ -n "${BISPEC_WORK:-}" ]; then
  work=$BISPEC_WORK
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
python=""
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import numpy, h5py' 2>/dev/null; then python=$candidate; break; fi
done
[ -n "$python" ] || { echo "needs a python with numpy and h5py" >&2; exit 1; }

stem="$work/snap_${np}_${nfiles}_${box}"
first="$stem.hdf5"
[ "$nfiles" -gt 1 ] && first="$stem.0.hdf5"
if [ ! -f "$first" ]; then
  echo "== writing ${np}^3 particles in $nfiles file(s) under $work"
  "$python" - "$stem" "$np" "$nfiles" "$box" <<'EOF'
import sys
import numpy as np
import h5py
stem, np_side, nfiles, box = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
total = np_side ** 3
rng = np.random.default_rng(1)
centres = rng.uniform(0, box, size=(4096, 3))
bounds = [total * p // nfiles for p in range(nfiles + 1)]
for p in range(nfiles):
    name = f"{stem}.hdf5" if nfiles == 1 else f"{stem}.{p}.hdf5"
    count = bounds[p + 1] - bounds[p]
    with h5py.File(name + ".tmp", "w") as f:
        h = f.create_group("Header")
        h.attrs["BoxSize"] = box
        h.attrs["Redshift"] = 0.0
        h.attrs["Time"] = 1.0
        h.attrs["NumFilesPerSnapshot"] = nfiles
        this_file = np.zeros(6, dtype=np.int64); this_file[1] = count
        totals = np.zeros(6, dtype=np.int64); totals[1] = total
        h.attrs["NumPart_ThisFile"] = this_file
        h.attrs["NumPart_Total"] = totals
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.int64)
        mass = np.zeros(6); mass[1] = 1.0
        h.attrs["MassTable"] = mass
        f.create_group("Parameters").attrs["UnitLength_in_cm"] = 3.085678e24
        coordinates = f.create_dataset("PartType1/Coordinates", (count, 3), dtype=np.float32)
        step = 1 << 22
        for start in range(0, count, step):
            rows = min(step, count - start)
            pos = rng.uniform(0, box, size=(rows, 3))
            clump = rng.random(rows) < 0.5
            pos[clump] = centres[rng.integers(0, len(centres), clump.sum())] + rng.normal(0, 5, (clump.sum(), 3))
            coordinates[start:start + rows] = np.mod(pos, box).astype(np.float32) % np.float32(box)
    import os
    os.replace(name + ".tmp", name)
EOF
fi

[ -n "${WRITE_ONLY:-}" ] && exit 0

run() {  # run SETTING: one measurement
  local setting=$1
  # shellcheck disable=SC2086
  mpirun "${flags[@]}" -np "$ranks" "$bin" measure --input "$first" --ngrid "$n" --interlace \
    --cache-dir "$work/cache" --output "$work/out.h5" --overwrite $extra $setting >"$work/log" 2>&1 ||
    { cat "$work/log"; exit 1; }
  echo "== ${np}^3 particles in $nfiles file(s), N=$n, $ranks rank(s), settings: ${setting:-default}"
  grep -E '^memory estimate|^\[stage\] (read|fft|shell grid|triangle counts|bispectrum)|^done' "$work/log"
  awk -v total=$((np * np * np)) '/^\[stage\] read\+distribute\+assign/ { t = $3 }
       /^done:/ { for (i = 1; i <= NF; ++i) if ($i == "rank") peak = $(i + 1) }
       END { printf "read+distribute+assign %.3f s = %.1f ns per particle; peak %s GB per rank\n", t, t / total * 1e9, peak }' "$work/log"
}
for i in $(seq "$repeat"); do
  for setting in "${settings[@]}"; do run "$setting"; done
done
