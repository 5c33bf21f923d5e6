#!/usr/bin/env bash
# The redshift-space bispectrum multipoles against the real-space run, stage by stage: one 2LPT
# snapshot of NP^3 particles with velocities (`bispec ics`, z = 0, 1000 Mpc/h), measured on an N^3
# mesh on RANKS ranks, "real" (plain `measure`) and "rsd" (`--rsd-axis z --multipoles 0,2,4`: B and
# its 6 Legendre-weighted products per combination, docs/conventions.md: Redshift space), both
# warm (the triangle counts and FFTW plans read from one cache folder, filled by a first run of
# each that is not counted). REPEAT times, the runs alternating; with BASE_BIN=other/bispec that
# binary's two runs follow this one's in every round, on the same snapshot and cache. Prints, per
# binary and case, the min and median of each stage's time from the log: the bispectrum stage and
# its split (shell fields, the pruned transforms of them, FFTW's executes of those, the kernel),
# the power stage and the whole run (the `done:` line), then the rsd/real ratio of each (min over
# min, median over median), and with BASE_BIN each stage of this binary against the base's. Both
# binaries must agree on the cache's format.
# Usage: [REPEAT=3] [BASE_BIN=path] [RANKS=2] bench/rsd_multipoles.sh [N=256] [NP=256]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-256}
np=${2:-256}
repeat=${REPEAT:-3}
ranks=${RANKS:-2}
bin=${BISPEC_BIN:-build/bin/bispec}
base=${BASE_BIN:-}
source scripts/mpi-flags.bash
mpi_flags_for "$ranks"
flags=("${mpi_flags[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun "${flags[@]}" -np 2 "$bin" ics --particles "$np" --box 1000 --seed 1 --redshift 0 \
  --output "$work/snap" --quiet
# run TAG BINARY CASE: one measurement; its stage times appended to $work/times as
# "TAG CASE stage seconds" lines.
run() {
  local tag=$1 program=$2 case=$3 options=()
  [ "$case" = real ] || options=(--rsd-axis z --multipoles 0,2,4)
  mpirun "${flags[@]}" -np "$ranks" "$program" measure --input "$work/snap.hdf5" --ngrid "$n" \
    --cache-dir "$work/cache" --output "$work/out_${tag}_$case.h5" --overwrite "${options[@]}" \
    >"$work/log" 2>&1
  awk -v tag="$tag" -v case="$case" '
    function seconds(s) { sub(/[s,;)]*$/, "", s); return s }
    /^\[stage\]/ {  # every stage: its name (words joined by _) and its time
      name = $2
      for (i = 3; i < NF && $i !~ /^[0-9.]+$/; ++i) name = name "_" $i
      print tag, case, name, $i
    }
    /^\[stage\] bispectrum/ {
      for (i = 1; i < NF; ++i) {
        if ($i == "fields") print tag, case, "shell_fields", seconds($(i + 1))
        if ($i == "transforms") print tag, case, "pruned_transforms", seconds($(i + 1))
        if ($i == "FFTW" && $(i + 1) != "planning") print tag, case, "fftw_executes", seconds($(i + 1))
        if ($i == "kernel") print tag, case, "kernel", seconds($(i + 1))
      }
    }
    /^done:/ { for (i = 1; i < NF; ++i) if ($i == "in") print tag, case, "total", seconds($(i + 1)) }' \
    "$work/log" >>"$work/times"
}
binaries=("this $bin")
[ -z "$base" ] || binaries+=("base $base")
# The first run of each fills the cache (counts, plans); not counted.
for b in "${binaries[@]}"; do
  for case in real rsd; do run warmup "${b#* }" "$case"; done
done
: >"$work/times"
for i in $(seq "$repeat"); do
  for b in "${binaries[@]}"; do
    for case in real rsd; do run "${b%% *}" "${b#* }" "$case"; done
  done
done
grep -h '^\[stage\]' "$work/log" | sed 's/^/last log: /'
awk -v k="$repeat" '
  { key = $1 " " $2 " " $3; v[key, ++count[key]] = $4; if (!($3 in seen)) { seen[$3] = 1; order[++ns] = $3 } tags[$1] = 1 }
  function sorted(key,    i, j, t, n) {  # v[key, 1..n] in increasing order
    n = count[key]
    for (i = 2; i <= n; ++i) for (j = i; j > 1 && v[key, j - 1] > v[key, j]; --j) { t = v[key, j]; v[key, j] = v[key, j - 1]; v[key, j - 1] = t }
    return n
  }
  END {
    for (tag in tags) {
      printf "== %s binary, %d alternated warm runs each: min / median (s), rsd/real\n", tag, k
      printf "%-24s %16s %16s %14s\n", "stage", "real", "rsd (0,2,4)", "rsd/real"
      for (s = 1; s <= ns; ++s) {
        r = tag " real " order[s]; d = tag " rsd " order[s]
        if (!count[r] || !count[d]) continue
        nr = sorted(r); nd = sorted(d)
        mr = v[r, int((nr + 1) / 2)]; md = v[d, int((nd + 1) / 2)]
        printf "%-24s %7.3f / %6.3f %7.3f / %6.3f %6.2f / %5.2f\n", order[s], v[r, 1], mr, v[d, 1], md,
          (v[r, 1] > 0 ? v[d, 1] / v[r, 1] : 0), (mr > 0 ? md / mr : 0)
      }
    }
    if (!("base" in tags)) exit
    printf "== this binary against the base, min / median (s), this/base\n"
    printf "%-24s %16s %16s %14s\n", "case, stage", "this", "base", "this/base"
    for (c = 1; c <= 2; ++c) {
      case = c == 1 ? "real" : "rsd"
      for (s = 1; s <= ns; ++s) {
        a = "this " case " " order[s]; b = "base " case " " order[s]
        if (!count[a] || !count[b]) continue
        na = sorted(a); nb = sorted(b)
        ma = v[a, int((na + 1) / 2)]; mb = v[b, int((nb + 1) / 2)]
        printf "%-24s %7.3f / %6.3f %7.3f / %6.3f %6.2f / %5.2f\n", case " " order[s], v[a, 1], ma, v[b, 1], mb,
          (v[b, 1] > 0 ? v[a, 1] / v[b, 1] : 0), (mb > 0 ? ma / mb : 0)
      }
    }
  }' "$work/times"
