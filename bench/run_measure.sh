#!/usr/bin/env bash
# Whole-run benchmark: writes a demo snapshot of NP^3 particles and measures it on an N^3 mesh at
# each rank count twice, "cold" (triangle counts computed, in a fresh cache folder) and "warm" (read
# from that cache), printing each stage's wall time from bispec's log and the peak memory per rank.
# Usage: bench/run_measure.sh [N=128] [NP=128] [RANKS="1 2"]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-128}
np=${2:-128}
ranks=${3:-"1 2"}
bin=${BISPEC_BIN:-build/bin/bispec}
flags=()
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
flags+=(--oversubscribe)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun "${flags[@]}" -np 2 "$bin" example --particles "$np" --box 1000 --output "$work/snap" --quiet
for r in $ranks; do
  for cache in cold warm; do
    echo "== N=$n, ${np}^3 particles, $r rank(s), $cache"
    /usr/bin/time -f "wall %e s, max RSS of one rank %M kB" \
      mpirun "${flags[@]}" -np "$r" "$bin" measure --input "$work/snap.hdf5" --ngrid "$n" \
      --cache-dir "$work/cache_$r" --output "$work/out_$r.h5" --overwrite 2>&1 | grep -E '^\[stage\]|^done|wall'
  done
done
