#!/usr/bin/env bash
# Whole-run benchmark of `bispec evolve` (docs/evolve.md): `bispec ics` particles (NP^3 in 1600 Mpc/h
# at z = 49), evolved to z = 0 with STEPS steps on each PM grid at each rank count; prints the
# seconds per step (the mean over the run, writes excluded, from the last step line), the whole run
# and the peak memory per rank. Timings on a shared machine scatter: compare `uptime`'s load.
# Usage: bench/run_evolve.sh [NP=128] [PM="128 256"] [RANKS="1 2"] [STEPS=10]
set -euo pipefail
cd "$(dirname "$0")/.."
np=${1:-128}
pms=${2:-"128 256"}
ranks=${3:-"1 2"}
steps=${4:-10}
bin=${BISPEC_BIN:-build/bin/bispec}
source scripts/mpi-flags.bash
mpi_flags_for 3  # up to 3 ranks below
flags=("${mpi_flags[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun "${flags[@]}" -np 2 "$bin" ics --particles "$np" --seed 1 --redshift 49 --output "$work/ics" --quiet
echo "load before: $(uptime)"
for pm in $pms; do
  for r in $ranks; do
    mpirun "${flags[@]}" -np "$r" "$bin" evolve --input "$work/ics.hdf5" --output "$work/ev" --steps "$steps" \
      --pm-grid "$pm" --overwrite --threads 1 >"$work/log" 2>&1
    per_step=$(grep "^step $steps/$steps" "$work/log" | sed 's/.*), \([0-9.e+-]*\) s\/step.*/\1/')
    total=$(grep '^done in' "$work/log" | sed 's/done in \([0-9.]*\) s; peak memory per rank \(.*\)/\1 s, peak \2/')
    echo "${np}^3 particles, PM ${pm}^3, $r rank(s): $per_step s/step; run $total"
  done
done
echo "load after: $(uptime)"
