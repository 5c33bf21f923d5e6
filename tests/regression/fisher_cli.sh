#!/usr/bin/env bash
# End-to-end `bispec fisher` (docs/fisher.md): a suite of six seeds with fnl = 0, +100 and -100, each
# member the demo snapshot of its own seed measured on a 16^3 mesh and labelled with --fnl --seed.
# Forecast as a plain process and at 2 ranks with every covariance: the table has the documented
# columns and one row per kmax step, the HDF5 file sits beside it, and the answer does not depend on
# the rank count. Bad suites (members of different binnings, a seed missing its -f partner, fNL = 0
# only, a singular covariance) fail with one `bispec:` line and leave the directory as it was.
# Usage: bash fisher_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

member() { demo_member 16 "$@"; }

seeds=(1 2 3 4 5 6)
for s in "${seeds[@]}"; do
  if ! member "g$s" "$s" 0 "$s" || ! member "p$s" $((s + 100)) 100 "$s" || ! member "m$s" $((s + 200)) -100 "$s" ||
     ! member "same$s" 1 0 "$s"; then
    echo "FAIL: could not make the members"; exit 1
  fi
done
member dk2 2 0 2 --dk 2
rm -f snap*.hdf5
members=(g*.h5 p*.h5 m*.h5)
same_gaussian=(same*.h5 p*.h5 m*.h5)  # every fNL = 0 member the same field: zero sample variance

for covariance in gaussian sample shrinkage; do
  for launch in plain 2; do
    out=f_${covariance}_$launch
    if ! run "$launch" fisher --output "$out" --covariance "$covariance" "${members[@]}"; then
      fail "[$launch] fisher --covariance $covariance: exit status $?"; cat "$work/logs/stderr"; continue
    fi
    if [ ! -f "$out.h5" ] || [ ! -f "$out.txt" ]; then fail "[$launch] $covariance: missing $out.txt or $out.h5"; continue; fi
    # The documented header, then rows of four numbers (nan allowed), kmax ascending.
    if grep -q '^# columns: kmax sigma_P sigma_B sigma_PB$' "$out.txt" &&
       awk '/^#/ { next } { if (NF != 4 || $1 <= prev) bad = 1; prev = $1; ++rows } END { exit bad || rows < 2 }' "$out.txt"; then
      pass "[$launch] $covariance: $(grep -vc '^#' "$out.txt") kmax rows, last: $(tail -n 1 "$out.txt")"
    else
      fail "[$launch] $covariance: table not as documented"; cat "$out.txt"
    fi
    grep -q 'sigma(fNL) = ' "$work/logs/stdout" || fail "[$launch] $covariance: the log lacks the forecast"
  done
  # One rank or two: the same numbers (rank 0 does the work).
  cmp -s "f_${covariance}_plain.txt" "f_${covariance}_2.txt" && pass "[1 vs 2] $covariance: identical tables" ||
    fail "[1 vs 2] $covariance: the tables differ"
done
# 6 realizations support a sample covariance of at most 3 points: P+B at the largest kmax (3 shells
# and 1 triangle) is nan, with a note in the log; every other sigma is a positive number.
run plain fisher --output f_sample_again --covariance sample "${members[@]}"
if [ "$(grep -v '^#' f_sample_plain.txt | grep -o nan | wc -l)" -eq 1 ] &&
   tail -n 1 f_sample_plain.txt | grep -q ' nan$' &&
   grep -v '^#' f_sample_plain.txt | tr ' ' '\n' | grep -v nan | awk '!($1 > 0) { bad = 1 } END { exit bad }' &&
   grep -q 'note: P+B: 6 realizations support a sample covariance of at most 3 points' "$work/logs/stdout"; then
  pass "[plain] sample: nan (and a note) only where N <= points + 2"
else
  fail "[plain] sample: nan rows not as documented"; cat f_sample_plain.txt "$work/logs/stdout"
fi

# Refusals: one `bispec:` line, nothing written.
printf 'previous forecast, must survive\n' > kept.txt
for launch in plain 2; do
  check_command "$launch" "members of different binnings" "dk 2 differs" fisher --output bad g1.h5 dk2.h5 g3.h5 \
    g4.h5 g5.h5 g6.h5 p*.h5 m*.h5
  check_command "$launch" "a seed missing its -f partner" "seed 3 has no member with fnl = -100" fisher \
    --output bad g*.h5 p*.h5 m1.h5 m2.h5 m4.h5 m5.h5 m6.h5
  check_command "$launch" "no -f member" "the derivative" fisher --output bad g*.h5 p*.h5
  check_command "$launch" "fNL = 0 only" "every member has fnl = 0" fisher --output bad g*.h5
  check_command "$launch" "a singular covariance" "is singular" fisher --output bad --covariance sample \
    "${same_gaussian[@]}"
  check_command "$launch" "an existing output" "kept.txt" fisher --output kept "${members[@]}"
  check_command "$launch" "unknown covariance" "--covariance" fisher --output bad --covariance wishart "${members[@]}"
  check_command "$launch" "no members" "no members given" fisher --output bad
done

finish fisher_cli
