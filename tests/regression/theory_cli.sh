#!/usr/bin/env bash
# End-to-end `bispec theory` (SPEC §11, issue 5 tree level): summary, power and bispectrum (from a
# triangle table and from a measurement file) as a plain process and at 2 ranks, checking the
# `name: value` lines, the column headers, row and column counts, log spacing, σ8 of the default
# cosmology; and that bad invocations fail with one `bispec:` line and leave the directory unchanged.
# Usage: bash theory_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

fail() { echo "FAIL $*"; failures=$((failures + 1)); }
pass() { echo "PASS $*"; }

# run LAUNCH ARGS...: `bispec ARGS...` as a plain process or at LAUNCH ranks; stdout/stderr to logs.
run() {
  local launch=$1
  shift
  local -a launcher=()
  [ "$launch" = plain ] || launcher=("$mpiexec" "${mpiexec_flags[@]}" -np "$launch")
  timeout 60 "${launcher[@]}" "$bispec" "$@" > "$work/logs/stdout" 2> "$work/logs/stderr"
}

data_rows() { grep -v '^#' "$1" | grep -c .; }
# Prints the distinct field counts of the data rows (one number if the table is rectangular).
field_counts() { grep -v '^#' "$1" | awk 'NF { print NF }' | sort -u | tr '\n' ' '; }

# A measurement to evaluate --from against: the demo snapshot measured on a 32^3 mesh.
if ! "$bispec" example --particles 16 --box 200 --output snap > "$work/logs/example" 2>&1 ||
   ! "$bispec" measure --input snap.hdf5 --ngrid 32 --output meas.h5 --text meas.txt --quiet > "$work/logs/measure" 2>&1; then
  echo "FAIL: could not make the measurement file"; cat "$work/logs/example" "$work/logs/measure"; exit 1
fi
# First table of meas.txt (bispectrum rows, up to the blank line), i1 i2 i3 columns.
measured_i123=$(awk '/^$/ { exit } !/^#/ && NF { print $1, $2, $3 }' meas.txt)
measured_rows=$(echo "$measured_i123" | grep -c .)
printf '# k1 k2 k3\n0.05 0.05 0.05\n0.02 0.1 0.1\n\n0.1 0.15 0.2   # scalene\n0.2 0.2 0.2\n' > tri.txt

for launch in plain 2; do
  # summary
  if run "$launch" theory summary --z 0; then
    missing=""
    for name in D f sigma8 k_nl h omega-m omega-b ns A-phi; do
      grep -q "^$name: " "$work/logs/stdout" || missing="$missing $name"
    done
    sigma8=$(awk -F': ' '$1 == "sigma8" { print $2 }' "$work/logs/stdout")
    if [ -n "$missing" ]; then
      fail "[$launch] summary: missing lines:$missing"
    elif ! awk -v s="$sigma8" 'BEGIN { exit !(s > 0.805 && s < 0.815) }'; then
      fail "[$launch] summary: sigma8 = $sigma8, expected 0.81 +- 0.005"
    else
      pass "[$launch] summary (sigma8 = $sigma8)"
    fi
  else
    fail "[$launch] summary: exit status $?"; cat "$work/logs/stderr"
  fi

  # power
  rm -f p.txt
  if run "$launch" theory power --z 1 --kmin 0.001 --kmax 1 --nk 31 --output p.txt; then
    if ! grep -qx '# columns: k P_lin P_nowiggle' p.txt; then
      fail "[$launch] power: column header"
    elif [ "$(data_rows p.txt)" -ne 31 ] || [ "$(field_counts p.txt)" != "3 " ]; then
      fail "[$launch] power: $(data_rows p.txt) rows with field counts $(field_counts p.txt), expected 31 x 3"
    elif ! grep -v '^#' p.txt | awk 'NR == 1 { first = $1 } { if (NR > 1) { r = $1 / prev; if (NR > 2 && (r / ratio - 1 > 1e-6 || ratio / r - 1 > 1e-6)) bad = 1; ratio = r }; prev = $1; if (!($2 > 0 && $3 > 0)) bad = 1 }
             END { exit !(!bad && (first - 0.001) ^ 2 < 1e-18 && (prev - 1) ^ 2 < 1e-18) }'; then
      fail "[$launch] power: k not log-spaced from kmin to kmax, or P <= 0"
    else
      pass "[$launch] power"
    fi
  else
    fail "[$launch] power: exit status $?"; cat "$work/logs/stderr"
  fi

  # bispectrum from a triangle table
  rm -f b.txt
  if run "$launch" theory bispectrum --triangles tri.txt --z 0 --fnl 100 --output b.txt; then
    if ! grep -qx '# columns: k1 k2 k3 B0 B112 B_tree B_sc01' b.txt; then
      fail "[$launch] bispectrum --triangles: column header"
    elif [ "$(data_rows b.txt)" -ne 4 ] || [ "$(field_counts b.txt)" != "7 " ]; then
      fail "[$launch] bispectrum --triangles: $(data_rows b.txt) rows, field counts $(field_counts b.txt), expected 4 x 7"
    elif ! grep -v '^#' b.txt | awk '{ if (!($4 > 0 && $5 > 0) || ($6 - $4 - $5) ^ 2 > (1e-8 * $6) ^ 2) bad = 1 } END { exit bad }'; then
      fail "[$launch] bispectrum --triangles: B0 > 0 and B_tree = B0 + B112 do not hold"
    else
      pass "[$launch] bispectrum --triangles"
    fi
  else
    fail "[$launch] bispectrum --triangles: exit status $?"; cat "$work/logs/stderr"
  fi

  # bispectrum at the effective triangles of a measurement
  rm -f bf.txt
  if run "$launch" theory bispectrum --from meas.h5 --output bf.txt; then
    got_i123=$(grep -v '^#' bf.txt | awk 'NF { print $1, $2, $3 }')
    if ! grep -qx '# columns: i1 i2 i3 k1 k2 k3 B0 B112 B_tree B_sc01' bf.txt; then
      fail "[$launch] bispectrum --from: column header"
    elif [ "$(data_rows bf.txt)" -ne "$measured_rows" ] || [ "$(field_counts bf.txt)" != "10 " ]; then
      fail "[$launch] bispectrum --from: $(data_rows bf.txt) rows, field counts $(field_counts bf.txt), expected $measured_rows x 10"
    elif [ "$got_i123" != "$measured_i123" ]; then
      fail "[$launch] bispectrum --from: i1 i2 i3 differ from the measurement's"
    elif ! grep -qx '# z: 0' bf.txt; then
      fail "[$launch] bispectrum --from: z not taken from the measurement"
    else
      pass "[$launch] bispectrum --from ($measured_rows rows)"
    fi
  else
    fail "[$launch] bispectrum --from: exit status $?"; cat "$work/logs/stderr"
  fi
done

# --transfer FILE: a flat T = 1 table must give P_lin above the EH98 no-wiggle P at k = 1 h/Mpc, and
# the file name in the header.
awk 'BEGIN { for (i = 0; i <= 70; ++i) printf "%.6e 1.0\n", 1e-5 * 10 ^ (i / 10) }' > flat_transfer.dat
rm -f pf.txt
if run plain theory power --z 0 --kmin 0.1 --kmax 1 --nk 2 --transfer flat_transfer.dat --output pf.txt; then
  if ! grep -qx '# transfer: flat_transfer.dat' pf.txt ||
     ! grep -v '^#' pf.txt | awk 'END { exit !($2 > 100 * $3) }'; then
    fail "[plain] power --transfer FILE: header or P_lin not from the file"
  else
    pass "[plain] power --transfer FILE"
  fi
else
  fail "[plain] power --transfer FILE: exit status $?"; cat "$work/logs/stderr"
fi

# Errors: non-zero exit within 20 s, one `bispec:` line naming NEEDLE, the directory unchanged.
printf 'previous table, must survive\n' > existing.txt
printf '0.1 0.1 0.1\n0.1 0.1 0.5\n' > open.txt
for launch in plain 2; do
  check_command "$launch" "one loop" "not implemented yet" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --one-loop --output new.txt
  check_command "$launch" "unknown option" "--bogus" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --bogus 1 --output new.txt
  check_command "$launch" "option of another action" "--kmin" theory summary --z 0 --kmin 0.01
  check_command "$launch" "unknown action" "spectrum" theory spectrum --z 0
  check_command "$launch" "missing --z" "--z" theory power --kmin 0.01 --kmax 1 --nk 4 --output new.txt
  check_command "$launch" "malformed number" "--nk" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4x --output new.txt
  check_command "$launch" "existing output" "existing.txt" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --output existing.txt
  check_command "$launch" "triangle that does not close" "open.txt:2" theory bispectrum --triangles open.txt --z 0 --output new.txt
  check_command "$launch" "both inputs" "--triangles" theory bispectrum --triangles tri.txt --from meas.h5 --z 0 --output new.txt
  check_command "$launch" "missing measurement" "no_such.h5" theory bispectrum --from no_such.h5 --output new.txt
  check_command "$launch" "unknown transfer" "eh99" theory summary --z 0 --transfer eh99
done

finish theory_cli
