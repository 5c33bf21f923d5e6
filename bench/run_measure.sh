#!/usr/bin/env bash
# Whole-run benchmark: writes a demo snapshot of NP^3 particles and measures it on an N^3 mesh at
# each rank count, "cold" (triangle counts computed and FFTW plans measured, in a fresh cache folder)
# and "warm" (both read from that cache), printing each stage's wall time from bispec's log (the
# bispectrum stage split into shell fields and kernel, with the kernel's GFLOP/s), the whole run
# against its own shell fields, and the peak memory per rank. With REPEAT=k the warm run is repeated
# k times, the rank counts alternating, and the minimum and median totals are printed (timings on a
# shared machine scatter), with the speed-up from the first rank count to each other. With
# BASE_BIN=other/bispec as well, every repeat runs that binary right after this one on the same
# snapshot and with the same warm cache (the two must agree on its format), and the totals of both
# and their ratio are printed: a before/after comparison whose alternation spreads the machine's
# load over both.
# Usage: [REPEAT=k] [BASE_BIN=path] bench/run_measure.sh [N=128] [NP=128] [RANKS="1 2"]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-128}
np=${2:-128}
ranks=${3:-"1 2"}
repeat=${REPEAT:-1}
bin=${BISPEC_BIN:-build/bin/bispec}
base=${BASE_BIN:-}
source scripts/mpi-flags.bash
mpi_flags_for 3  # up to 3 ranks below
flags=("${mpi_flags[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun "${flags[@]}" -np 2 "$bin" example --particles "$np" --box 1000 --output "$work/snap" --quiet
run() {  # run RANKS [BINARY]: one measurement, its log lines kept in $work/log
  local program=${2:-$bin} tag=${2:+_base}
  /usr/bin/time -f "wall %e s, max RSS of one rank %M kB" \
    mpirun "${flags[@]}" -np "$1" "$program" measure --input "$work/snap.hdf5" --ngrid "$n" \
    --cache-dir "$work/cache_$1" --output "$work/out_$1$tag.h5" --overwrite >"$work/log" 2>&1
  grep -E '^\[stage\]|^done|wall' "$work/log"
  # The ratio: the whole run against its own shell fields (their FFTs), from the same log.
  awk '/^\[stage\] bispectrum/ { for (i = 1; i < NF; ++i) if ($i == "fields") fft = $(i + 1) }
       /^done:/ { for (i = 1; i < NF; ++i) if ($i == "in") total = $(i + 1) }
       END { if (fft > 0) printf "whole run / its shell fields: %.1f (%s s / %s s)\n", total / fft, total, fft }' "$work/log"
}
for r in $ranks; do
  for cache in cold warm; do
    echo "== N=$n, ${np}^3 particles, $r rank(s), $cache"
    run "$r"
    if [ -n "$base" ] && [ "$cache" = warm ]; then
      echo "== the same with $base"
      run "$r" "$base"
    fi
  done
done
if [ "$repeat" -gt 1 ]; then
  for i in $(seq "$repeat"); do
    for r in $ranks; do
      run "$r" | sed -n 's/^done: .* in \([0-9.]*\) s;.*/\1/p' >>"$work/totals_$r"
      [ -z "$base" ] || run "$r" "$base" | sed -n 's/^done: .* in \([0-9.]*\) s;.*/\1/p' >>"$work/base_$r"
    done
  done
  if [ -n "$base" ]; then
    for r in $ranks; do
      paste <(sort -g "$work/totals_$r") <(sort -g "$work/base_$r") | awk -v r="$r" -v k="$repeat" \
        '{a[NR]=$1; b[NR]=$2} END {m=int((NR+1)/2); printf "== %s rank(s), %d alternated warm runs: this %.3f s min, %.3f s median; base %.3f s min, %.3f s median; this/base %.3f (min), %.3f (median)\n", r, k, a[1], a[m], b[1], b[m], a[1]/b[1], a[m]/b[m]}'
    done
  fi
  for r in $ranks; do
    sort -g "$work/totals_$r" | awk -v r="$r" -v k="$repeat" \
      '{t[NR]=$1} END {printf "== %s rank(s), %d warm runs: min %.3f s, median %.3f s\n", r, k, t[1], t[int((NR+1)/2)]}' |
      tee -a "$work/summary"
  done
  # The scaling figure: the first rank count's times over each other's (min over min, median
  # over median).
  awk 'NR == 1 {r0 = $2; m0 = $8; d0 = $11} NR > 1 {printf "== speed-up %s -> %s rank(s): %.2f (min), %.2f (median)\n", r0, $2, m0 / $8, d0 / $11}' \
    "$work/summary"
fi
