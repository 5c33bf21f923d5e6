#!/usr/bin/env bash
# The shell grid sized by kmax (docs/conventions.md: Shells) against the shell stages on the whole
# mesh: writes a demo snapshot of NP^3 particles in a BOX Mpc/h box and measures it on an N^3 mesh
# at KMAX h/Mpc with --shell-grid full and --shell-grid auto, alternating the two REPEAT times
# (a shared machine's load then falls on both alike), each with its cache folder made warm by a
# first run (triangle counts and FFTW plans). Prints, per run, the bispectrum stage (and its split),
# the copy onto the shell grid, the whole run and the peak memory per rank, then the minimum and
# median bispectrum stage of each and their ratio, and checks that both give the same B to 1e-5 of
# the largest |B| and the same N_tri.
# Usage: [REPEAT=3] [RANKS=2] [BOX=1600] [KMAX=0.3] [EXTRA="--memory-budget 4"]
#        bench/run_shell_grid.sh [N=256] [NP=256]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-256}
np=${2:-256}
repeat=${REPEAT:-3}
ranks=${RANKS:-2}
box=${BOX:-1600}
kmax=${KMAX:-0.3}
extra=${EXTRA:-}
bin=${BISPEC_BIN:-build/bin/bispec}
python=/usr/bin/python3  # Debian's, with numpy and h5py
source scripts/mpi-flags.bash
mpi_flags_for 3  # up to 3 ranks below
flags=("${mpi_flags[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun "${flags[@]}" -np 2 "$bin" example --particles "$np" --box "$box" --output "$work/snap" --quiet
run() {  # run GRID: one measurement with --shell-grid GRID, its log in $work/log_GRID
  # shellcheck disable=SC2086
  mpirun "${flags[@]}" -np "$ranks" "$bin" measure --input "$work/snap.hdf5" --ngrid "$n" --kmax "$kmax" \
    --shell-grid "$1" --cache-dir "$work/cache_$1" --output "$work/out_$1.h5" --overwrite $extra >"$work/log_$1" 2>&1
  grep -E '^shell grid|^\[stage\] (shell grid|triangle counts|bispectrum)|^done' "$work/log_$1" | sed "s/^/  $1: /"
  sed -n 's/^\[stage\] bispectrum *\([0-9.e+-]*\) s.*/\1/p' "$work/log_$1" >>"$work/bispectrum_$1"
}
echo "== N=$n, ${np}^3 particles, box $box Mpc/h, kmax $kmax h/Mpc, $ranks rank(s); first (cold) runs"
run full
run auto
: >"$work/bispectrum_full"
: >"$work/bispectrum_auto"
for i in $(seq "$repeat"); do
  echo "== warm, repeat $i"
  run full
  run auto
done
paste <(sort -g "$work/bispectrum_full") <(sort -g "$work/bispectrum_auto") | awk -v k="$repeat" \
  '{a[NR]=$1; b[NR]=$2} END {m=int((NR+1)/2); printf "== bispectrum stage, %d alternated warm runs: full %.3f s min, %.3f s median; auto %.3f s min, %.3f s median; full/auto %.2f (min), %.2f (median)\n", k, a[1], a[m], b[1], b[m], a[1]/b[1], a[m]/b[m]}'
"$python" - "$work/out_full.h5" "$work/out_auto.h5" <<'EOF'
import sys
import h5py
import numpy as np
full, auto = (h5py.File(p, "r") for p in sys.argv[1:3])
bf, ba = full["bispectrum/B"][...], auto["bispectrum/B"][...]
nf, na = full["bispectrum/ntri"][...], auto["bispectrum/ntri"][...]
worst = np.max(np.abs(ba - bf)) / np.max(np.abs(bf))
print(f"== shell grids {full.attrs['shell_grid']} and {auto.attrs['shell_grid']}: {len(bf)} triangles, "
      f"N_tri {'equal' if np.array_equal(nf, na) else 'DIFFERENT'}, max |dB| / max |B| = {worst:.2e}")
sys.exit(0 if np.array_equal(nf, na) and worst < 1e-5 else 1)
EOF
