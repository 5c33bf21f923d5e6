#!/usr/bin/env bash
# What a first run tells the user (docs/conventions.md: Performance options): more threads than the
# node's cores get one warning from rank 0 on stderr (none at one thread), with --quiet too; a missing --cache-dir is created
# with its parents and the log says so (once: not again when it exists); the bispectrum stage's log
# line names the FFTW planning time beside the shell fields and the kernel.
# Usage: bash first_run.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

"$bispec" example --particles 16 --box 200 --output snap --quiet
log="$work/logs/stdout"

# count PATTERN: lines of the last run's log matching the extended regular expression; warnings:
# the same on stderr.
count() { grep -cE -- "$1" "$log"; }
warnings() { grep -cE -- "$1" "$work/logs/stderr"; }

# More threads than the machine has cores (64, as a user tried on 2 cores, or more on a larger one).
many=$(nproc --all)
many=$((many < 64 ? 64 : many + 1))
# Cold, plain process, $many threads.
cache="$work/new/deeper/cache"
if run plain measure --input snap.hdf5 --ngrid 16 --threads "$many" --cache-dir "$cache" --output a.h5; then
  n=$(warnings "^bispec: warning: $many threads in 1 rank\\(s\\) on a node whose ranks may use [0-9]+ core\\(s\\)")
  [ "$n" -eq 1 ] && pass "[plain] --threads $many: one warning" || fail "[plain] --threads $many: $n warnings"
  n=$(count "^created the cache folder $cache\$")
  [ "$n" -eq 1 ] && pass "[plain] missing --cache-dir created and logged" ||
    fail "[plain] 'created the cache folder' logged $n times"
  if ls "$cache"/triangles_n16_*.h5 > /dev/null 2>&1; then pass "[plain] the cache holds the triangle counts"
  else fail "[plain] no triangle counts in $cache"; fi
  n=$(count '^\[stage\] bispectrum .*; FFTW planning [0-9.e-]+ s, shell fields [0-9.e-]+ s \(1 pruned transforms [0-9.e-]+ s, FFTW [0-9.e-]+ s of it\), kernel [0-9.e-]+ s')
  [ "$n" -eq 1 ] && pass "[plain] the bispectrum stage names its FFTW planning and its transforms' time" ||
    fail "[plain] bispectrum stage line: $(grep '^\[stage\] bispectrum' "$log")"
else
  fail "[plain] cold run failed: $(cat "$work/logs/stderr")"
fi

# Warm, one thread: no warning, and the existing cache folder is not announced again.
if run plain measure --input snap.hdf5 --ngrid 16 --threads 1 --cache-dir "$cache" --output b.h5; then
  [ "$(warnings 'warning:')" -eq 0 ] && pass "[plain] --threads 1: no warning" || fail "[plain] --threads 1 warned"
  [ "$(count '^created the cache folder')" -eq 0 ] && pass "[plain] an existing cache folder is not announced" ||
    fail "[plain] an existing cache folder was announced"
else
  fail "[plain] warm run failed: $(cat "$work/logs/stderr")"
fi

# Two ranks: one warning in all, from rank 0, counting both ranks' threads; --quiet keeps it.
if run 2 measure --input snap.hdf5 --ngrid 16 --threads "$many" --cache-dir "$cache" --output c.h5 --quiet; then
  n=$(warnings "^bispec: warning: $((2 * many)) threads in 2 rank\\(s\\) on a node")
  [ "$n" -eq 1 ] && [ "$(warnings 'warning:')" -eq 1 ] && pass "[2] --threads $many --quiet: one warning for the node" ||
    fail "[2] --threads $many: $(warnings 'warning:') warnings: $(grep 'warning:' "$work/logs/stderr")"
else
  fail "[2] run failed: $(cat "$work/logs/stderr")"
fi

finish first_run
