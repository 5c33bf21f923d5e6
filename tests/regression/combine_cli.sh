#!/usr/bin/env bash
# End-to-end `bispec combine` (docs/conventions.md: Realization suites): a suite of three seeds with fnl = 0, +100 and -100, each
# member the demo snapshot of its own seed measured on a 32^3 mesh and labelled with --fnl --seed.
# Combined as a plain process and at 2 ranks; every row of every shape-set table (the generic sets
# chosen to cover every triangle) is checked against a recomputation from the members' --text tables;
# the files given in another order give identical tables; and bad suites fail with one `bispec:`
# line naming the offending file and leave the directory as it was.
# Usage: bash combine_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"



# member NAME SNAPSHOT_SEED FNL SEED [MEASURE OPTIONS...]: NAME.h5 and NAME.txt on a 32^3 mesh.
member() {
  local name=$1
  demo_member 32 "$@" --text "$name.txt"
}

# The suite: G from snapshot seed S, +f from S + 100, -f from S + 200 (all labelled seed S), so that
# every combination has a spread.
for s in 1 2 3; do
  if ! member "g$s" "$s" 0 "$s" || ! member "p$s" $((s + 100)) 100 "$s" ||
     ! member "m$s" $((s + 200)) -100 "$s"; then
    echo "FAIL: could not make the members"; exit 1
  fi
done
# Odd members for the refusals.
"$bispec" measure --input snap203.hdf5 --ngrid 16 --fnl -100 --seed 3 --output ng16.h5 --quiet
member tsc 203 -100 3 --mas tsc
member f50 101 50 1
member dup 1 0 1
"$bispec" measure --input snap1.hdf5 --ngrid 32 --output nolabel.h5 --quiet
member shaped 1 0 1 --shapes
"$bispec" measure --input snap3.hdf5 --ngrid 32 --fnl 0 --seed 4 --output xpower.h5 --no-bispectrum --quiet
rm -f snap*.hdf5
members=(g1.h5 g2.h5 g3.h5 p1.h5 p2.h5 p3.h5 m1.h5 m2.h5 m3.h5)

# Bispectrum rows of the members: "role seed i1 i2 i3 B Q", role g, p or m.
for f in "${members[@]}"; do
  name=${f%.h5}
  awk -v role="${name:0:1}" -v seed="${name:1}" \
    '/^$/ { exit } !/^#/ && NF { print role, seed, $1, $2, $3, $12, $14 }' "$name.txt"
done > member_rows.dat
measured_rows=$(awk '/^$/ { exit } !/^#/ && NF' g1.txt | wc -l)

# check_table TABLE: recomputes every row's mean and error on the mean of B_G, B_NG, Q_G, ratio, diff
# and even from member_rows.dat; prints the triangles it checked; exits non-zero on a mismatch.
check_table() {
  awk '
    function check(name, values, n,    i, sum, mean, squares, err) {
      sum = 0; for (i = 1; i <= n; ++i) sum += values[i]; mean = sum / n
      squares = 0; for (i = 1; i <= n; ++i) squares += (values[i] - mean) ^ 2
      err = sqrt(squares / (n - 1) / n)
      if (!near($col[name "_mean"], mean) || !near($col[name "_err"], err)) {
        printf "row %s: %s %s +- %s, recomputed %.10e +- %.10e\n", key, name, $col[name "_mean"],
               $col[name "_err"], mean, err > "/dev/stderr"
        bad = 1
      }
    }
    function near(a, b,    d, scale) {
      d = a - b; scale = (a < 0 ? -a : a) + (b < 0 ? -b : b)
      return (d < 0 ? -d : d) <= 1e-7 * scale + 1e-300
    }
    NR == FNR { B[$1, $2, $3 " " $4 " " $5] = $6; Q[$1, $2, $3 " " $4 " " $5] = $7; seeds[$2] = 1; next }
    /^# columns:/ { for (i = 3; i <= NF; ++i) col[$i] = i - 2; next }
    /^#/ || !NF { next }
    {
      key = $col["i1"] " " $col["i2"] " " $col["i3"]; n = 0
      for (s in seeds) {
        g = B["g", s, key]; p = B["p", s, key]; m = B["m", s, key]
        if (g == "" || p == "" || m == "") {
          print "row " key ": not in every member" > "/dev/stderr"; bad = 1; next
        }
        ++n; bg[n] = g; bng[n] = p; qg[n] = Q["g", s, key]
        ratio[n] = p / g; diff[n] = p - g; even[n] = (p + m - 2 * g) / 2
      }
      if (n != 3) { print "row " key ": " n " realizations" > "/dev/stderr"; bad = 1 }
      check("B_G", bg, n); check("B_NG", bng, n); check("Q_G", qg, n)
      check("ratio", ratio, n); check("diff", diff, n); check("even", even, n)
      print key
    }
    END { exit bad }' member_rows.dat "$1"
}

all_pairs=(--generic 0.094,0.188 --generic 0.094,0.283 --generic 0.188,0.283 --generic 0.094,0.094
           --generic 0.188,0.188 --generic 0.283,0.283)
tables=(equilateral isosceles squeezed generic1 generic2 generic3 generic4 generic5 generic6)
for launch in plain 2; do
  out=suite_$launch
  if ! run "$launch" combine --output "$out.h5" "${all_pairs[@]}" "${members[@]}"; then
    fail "[$launch] combine: exit status $?"; cat "$work/logs/stderr"; continue
  fi
  missing=""
  for t in "${tables[@]}"; do [ -f "$out.$t.txt" ] || missing="$missing $out.$t.txt"; done
  [ -f "$out.h5" ] || missing="$missing $out.h5"
  if [ -n "$missing" ]; then fail "[$launch] combine: missing outputs:$missing"; continue; fi
  if ! grep -q '3 realization(s) (seeds 1 2 3), fnl = 0 and +100 and -100' "$work/logs/stdout" ||
     [ "$(grep -c '^wrote ' "$work/logs/stdout")" -ne 10 ]; then
    fail "[$launch] combine: log lacks the suite summary or the files written"; cat "$work/logs/stdout"
  fi
  covered=""
  ok=1
  for t in "${tables[@]}"; do
    if ! rows=$(check_table "$out.$t.txt" 2> "$work/logs/check"); then
      fail "[$launch] $t table differs from the recomputation"; cat "$work/logs/check"; ok=0
    elif [ -z "$rows" ]; then
      fail "[$launch] $t table has no rows"; ok=0
    fi
    covered="$covered"$'\n'"$rows"
  done
  n_covered=$(echo "$covered" | grep . | sort -u | wc -l)
  if [ "$n_covered" -ne "$measured_rows" ]; then
    fail "[$launch] the tables cover $n_covered of $measured_rows triangles"
  elif [ "$ok" -eq 1 ]; then
    pass "[$launch] every row of ${#tables[@]} tables ($n_covered triangles) matches the recomputation"
  fi
  # The generic table of one bin twice is ordered by theta, in [0, pi].
  if ! grep -v '^#' "$out.generic4.txt" |
       awk -v pi=3.14159265358979 '
         NF { if ($1 < prev || $1 < 0 || $1 > pi + 1e-9 || ($2 - $1 / pi) ^ 2 > 1e-16) bad = 1; prev = $1 }
         END { exit bad }'; then
    fail "[$launch] generic4: theta_eff not ascending in [0, pi] or theta_eff_over_pi wrong"
  fi
done

# The order of the files does not matter: the same tables, byte for byte.
shuffled=(m3.h5 g2.h5 p1.h5 m1.h5 p3.h5 g1.h5 m2.h5 g3.h5 p2.h5)
if run 2 combine --output shuffled.h5 "${all_pairs[@]}" "${shuffled[@]}"; then
  differ=""
  for t in "${tables[@]}"; do cmp -s "suite_plain.$t.txt" "shuffled.$t.txt" || differ="$differ $t"; done
  # HDF5 stores creation times; compare the dump where h5dump exists.
  if command -v h5dump > /dev/null &&
     ! diff <(h5dump suite_plain.h5 | tail -n +2) <(h5dump shuffled.h5 | tail -n +2) > /dev/null; then
    differ="$differ h5"
  fi
  [ -z "$differ" ] && pass "[2] files in another order: identical output" ||
    fail "[2] files in another order: differ in$differ"
else
  fail "[2] combine of shuffled files: exit status $?"; cat "$work/logs/stderr"
fi

# Without -f members: no even columns; --tables no writes the HDF5 file alone; a K above kmax gives
# an empty table saying why.
if run plain combine --output nominus.h5 --generic 0.094,5 --quiet g*.h5 p*.h5; then
  if grep -q even nominus.equilateral.txt ||
     ! grep -q '^# no rows: k2 = 5 h/Mpc is at or above kmax' nominus.generic1.txt ||
     [ -f nominus.generic2.txt ] || [ -s "$work/logs/stdout" ]; then
    fail "[plain] without -f: even columns, generic tables or --quiet wrong"
  else
    pass "[plain] without -f members, one --generic above kmax, --quiet"
  fi
else
  fail "[plain] combine without -f: exit status $?"; cat "$work/logs/stderr"
fi
if run plain combine --output notables.h5 --tables no --quiet "${members[@]}" &&
   [ -f notables.h5 ] && [ -z "$(ls notables.*.txt 2> /dev/null)" ]; then
  pass "[plain] --tables no"
else
  fail "[plain] --tables no"
fi
if run plain combine --output one.h5 --quiet g1.h5 p1.h5 && grep -Eq ' -?nan' one.equilateral.txt; then
  pass "[plain] one realization: errors are NaN"
else
  fail "[plain] one realization"
fi

# Gaussian-only sets and single files: means and errors of B_G, Q_G, P_G, no ratio columns.
gaussian_columns='# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B_G_mean B_G_err Q_G_mean Q_G_err'
for launch in plain 2; do
  if run "$launch" combine --output "gauss_$launch.h5" g1.h5 g2.h5 g3.h5 &&
     grep -q 'Gaussian only' "$work/logs/stdout" &&
     grep -qxF "$gaussian_columns" "gauss_$launch.equilateral.txt"; then
    pass "[$launch] Gaussian-only combine"
  else
    fail "[$launch] Gaussian-only combine"; cat "$work/logs/stdout" "$work/logs/stderr"
  fi
done
# B_G_mean of the Gaussian-only set against the mean of the three members' B, row by row.
if awk '$1 == "g" { sum[$3 " " $4 " " $5] += $6; n[$3 " " $4 " " $5]++ }
        END { for (k in sum) printf "%s %.15g\n", k, sum[k] / n[k] }' member_rows.dat | sort > gauss_expected.dat &&
   awk '!/^#/ && NF { print $1, $2, $3, $12 }' gauss_plain.equilateral.txt | sort > gauss_got.dat &&
   [ -s gauss_got.dat ] &&
   join <(awk '{ print $1 "_" $2 "_" $3, $4 }' gauss_expected.dat | sort) \
        <(awk '{ print $1 "_" $2 "_" $3, $4 }' gauss_got.dat | sort) |
     awk '{ d = $2 - $3; if (d < 0) d = -d; s = $2 < 0 ? -$2 : $2; if (d > 1e-8 * s + 1e-300) bad = 1; n++ }
          END { exit !(n > 0 && !bad) }'; then
  pass "[plain] Gaussian-only B_G_mean equals the members' mean"
else
  fail "[plain] Gaussian-only B_G_mean"
fi
if run plain combine --output single.h5 --quiet nolabel.h5 && grep -qxF "$gaussian_columns" single.squeezed.txt &&
   grep -Eq ' -?nan' single.squeezed.txt; then
  pass "[plain] one unlabelled file: a Gaussian-only set of one"
else
  fail "[plain] one unlabelled file"; cat "$work/logs/stderr"
fi

# Shape sets of one measurement: `measure --shapes` and `bispec shapes` write the same tables, whose B
# are the member's own rows.
for launch in plain 2; do
  if run "$launch" shapes --input shaped.h5 --output "again_$launch" &&
     for set in equilateral isosceles squeezed generic1 generic2; do
       diff <(grep -v '^#' "shaped.$set.txt") <(grep -v '^#' "again_$launch.$set.txt") > /dev/null || exit 1
     done; then
    pass "[$launch] bispec shapes = measure --shapes"
  else
    fail "[$launch] bispec shapes differs from measure --shapes"; cat "$work/logs/stderr"
  fi
done
equilateral_rows=$(awk '/^$/ { exit } !/^#/ && NF && $1 == $2 && $2 == $3 { print $1, $2, $3, $12 }' shaped.txt)
if [ -n "$equilateral_rows" ] &&
   [ "$equilateral_rows" = "$(awk '!/^#/ && NF { print $1, $2, $3, $12 }' shaped.equilateral.txt)" ] &&
   grep -q '^# x_column = k1_eff$' shaped.equilateral.txt; then
  pass "[plain] measure --shapes: equilateral rows and B as in --text"
else
  fail "[plain] measure --shapes equilateral table"
fi
check_command plain "shapes: existing table" "again_plain.equilateral.txt" shapes --input shaped.h5 --output again_plain
check_command 2 "shapes: missing input" "no_such.h5" shapes --input no_such.h5
printf 'previous table, must survive\n' > kept_m.squeezed.txt
check_command plain "measure --shapes: existing table" "kept_m.squeezed.txt" measure --input g1.h5 --ngrid 32 \
  --output kept_m.h5 --shapes

# Refusals: one `bispec:` line naming the offending file, nothing written.
printf 'previous table, must survive\n' > kept.squeezed.txt
for launch in plain 2; do
  check_command "$launch" "member without labels" "nolabel.h5" combine --output bad.h5 "${members[@]}" \
    nolabel.h5
  check_command "$launch" "mismatched ngrid" "ng16.h5" combine --output bad.h5 g1.h5 g2.h5 g3.h5 p1.h5 p2.h5 \
    p3.h5 m1.h5 m2.h5 ng16.h5
  check_command "$launch" "mismatched mas" "tsc.h5" combine --output bad.h5 g1.h5 g2.h5 g3.h5 p1.h5 p2.h5 \
    p3.h5 m1.h5 m2.h5 tsc.h5
  check_command "$launch" "two nonzero |fnl|" "f50.h5" combine --output bad.h5 "${members[@]}" f50.h5
  check_command "$launch" "duplicate seed and fnl" "dup.h5" combine --output bad.h5 "${members[@]}" dup.h5
  check_command "$launch" "member without its bispectrum" "xpower.h5: holds power spectra only" combine \
    --output bad.h5 "${members[@]}" xpower.h5
  check_command "$launch" "shapes of a power-only file" "xpower.h5: holds power spectra only" shapes \
    --input xpower.h5 --output bad
  check_command "$launch" "theory from a power-only file" "xpower.h5: holds power spectra only" theory \
    bispectrum --from xpower.h5 --output bad.txt
  check_command "$launch" "seed without a Gaussian member" "seed 2 has no Gaussian" combine --output bad.h5 \
    g1.h5 g3.h5 p1.h5 p2.h5 p3.h5
  check_command "$launch" "-f missing for one seed" "seed 2 has no member with fnl = -100" combine \
    --output bad.h5 g1.h5 g2.h5 g3.h5 p1.h5 p2.h5 p3.h5 m1.h5 m3.h5
  check_command "$launch" "existing output" "suite_plain.h5" combine --output suite_plain.h5 "${members[@]}"
  check_command "$launch" "existing table" "kept.squeezed.txt" combine --output kept.h5 "${members[@]}"
  check_command "$launch" "output is a member" "is also an input" combine --output g1.h5 --overwrite \
    --tables no "${members[@]}"
  check_command "$launch" "no member files" "no member files" combine --output bad.h5
  check_command "$launch" "missing member file" "no_such.h5" combine --output bad.h5 "${members[@]}" \
    no_such.h5
  check_command "$launch" "malformed --generic" "--generic" combine --output bad.h5 --generic 0.1 \
    "${members[@]}"
  check_command "$launch" "unknown option" "--bogus" combine --output bad.h5 --bogus "${members[@]}"
done

finish combine_cli
