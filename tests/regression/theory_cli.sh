#!/usr/bin/env bash
# End-to-end `bispec theory` (docs/conventions.md: Theory): summary, power (tree level and --one-loop) and
# bispectrum (from a triangle table and from a measurement file, text and HDF5 output, primordial
# templates, --one-loop with its columns, B_1loop = B_tree + the nine terms, the default --kir from the
# box, the same table at 1 and 2 ranks) as a plain process and at 2 ranks, checking the `name: value` lines, the column headers,
# row and column counts, log spacing, σ8 of the default cosmology, P_1loop = P_lin + P22 + P13 + P12,
# the same one-loop table at 1 and 2 ranks; and that bad invocations fail with one
# `bispec:` line and leave the directory unchanged.
# Usage: bash theory_cli.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"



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

  # one-loop power: columns, P_1loop = sum, P13 < 0 < P22, P12 linear in fNL (the run time is printed, not checked)
  rm -f p1.txt p1h.txt
  start=$(date +%s.%N)
  if run "$launch" theory power --z 0 --kmin 0.01 --kmax 0.3 --nk 50 --one-loop --fnl 100 --output p1.txt &&
     end=$(date +%s.%N) &&
     run "$launch" theory power --z 0 --kmin 0.01 --kmax 0.3 --nk 50 --one-loop --fnl 50 --output p1h.txt; then
    seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
    if ! grep -qx '# columns: k P_lin P_nowiggle P22 P13 P12 P_1loop' p1.txt; then
      fail "[$launch] power --one-loop: column header"
    elif [ "$(data_rows p1.txt)" -ne 50 ] || [ "$(field_counts p1.txt)" != "7 " ]; then
      fail "[$launch] power --one-loop: $(data_rows p1.txt) rows, field counts $(field_counts p1.txt), expected 50 x 7"
    elif ! grep -v '^#' p1.txt | awk '{ s = $2 + $4 + $5 + $6; if ((s - $7) ^ 2 > (1e-8 * $7) ^ 2 || !($4 > 0 && $5 < 0)) bad = 1 } END { exit bad }'; then
      fail "[$launch] power --one-loop: P_1loop != P_lin + P22 + P13 + P12, or the signs of P22, P13"
    elif ! paste <(grep -v '^#' p1.txt) <(grep -v '^#' p1h.txt) | awk '{ if (($6 / $13 - 2) ^ 2 > 1e-14 || $4 != $11) bad = 1 } END { exit bad }'; then
      fail "[$launch] power --one-loop: P12 not linear in fNL, or P22 depends on fNL"
    else
      pass "[$launch] power --one-loop ($seconds s for nk = 50)"
    fi
  else
    fail "[$launch] power --one-loop: exit status $?"; cat "$work/logs/stderr"
  fi
  cp p1.txt "p1_$launch.txt"

  # bispectrum from a triangle table
  rm -f b.txt
  if run "$launch" theory bispectrum --triangles tri.txt --z 0 --fnl 100 --output b.txt; then
    if ! grep -qx '# columns: k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle' b.txt; then
      fail "[$launch] bispectrum --triangles: column header"
    elif [ "$(data_rows b.txt)" -ne 4 ] || [ "$(field_counts b.txt)" != "8 " ]; then
      fail "[$launch] bispectrum --triangles: $(data_rows b.txt) rows, field counts $(field_counts b.txt), expected 4 x 8"
    elif ! grep -v '^#' b.txt | awk '{ if (!($4 > 0 && $5 > 0) || ($6 - $4 - $5) ^ 2 > (1e-8 * $6) ^ 2) bad = 1 } END { exit bad }'; then
      fail "[$launch] bispectrum --triangles: B0 > 0 and B_tree = B0 + B112 do not hold"
    elif ! grep -v '^#' b.txt | awk '{ r = $8 / $6; if (!(r > 0.8 && r < 1.2) || r == 1) bad = 1 } END { exit bad }'; then
      # B ∝ P², and the acoustic wiggles move P by up to ~5% near k = 0.05 h/Mpc.
      fail "[$launch] bispectrum --triangles: B_tree_nowiggle not within 20% of (and different from) B_tree"
    else
      pass "[$launch] bispectrum --triangles"
    fi
  else
    fail "[$launch] bispectrum --triangles: exit status $?"; cat "$work/logs/stderr"
  fi

  # one-loop bispectrum from a triangle table: columns, B_1loop = B_tree + the nine terms, fNL terms
  rm -f bl.txt
  start=$(date +%s.%N)
  if run "$launch" theory bispectrum --triangles tri.txt --z 0 --fnl 100 --one-loop --kir 0.004 --output bl.txt; then
    seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    if ! grep -qx '# columns: k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle B222 B123I B123II B114 B112II B122I B122II B113I B113II B_1loop Q_tree Q_1loop' bl.txt; then
      fail "[$launch] bispectrum --one-loop: column header"
    elif [ "$(data_rows bl.txt)" -ne 4 ] || [ "$(field_counts bl.txt)" != "20 " ]; then
      fail "[$launch] bispectrum --one-loop: $(data_rows bl.txt) rows, field counts $(field_counts bl.txt), expected 4 x 20"
    elif ! grep -v '^#' bl.txt | awk '{ s = $6; for (i = 9; i <= 17; ++i) s += $i; if ((s - $18) ^ 2 > (1e-8 * $18) ^ 2) bad = 1
             if (!($9 > 0 && $11 < 0 && $12 < 0 && $13 > 0)) bad = 1 } END { exit bad }'; then
      fail "[$launch] bispectrum --one-loop: B_1loop != B_tree + the nine terms, or signs of B222, B123II, B114, B112II"
    elif ! grep -qx '# kir: 0.004' bl.txt || ! head -1 bl.txt | grep -q '(one loop)'; then
      fail "[$launch] bispectrum --one-loop: kir or level not recorded"
    else
      pass "[$launch] bispectrum --one-loop ($seconds s for 4 triangles)"
    fi
  else
    fail "[$launch] bispectrum --one-loop: exit status $?"; cat "$work/logs/stderr"
  fi
  cp bl.txt "bl_$launch.txt"

  # at fNL = 0 the one-loop bispectrum of a triangle table needs no --kir: the fNL terms are 0
  if [ "$launch" = plain ]; then
    if run "$launch" theory bispectrum --triangles tri.txt --z 0 --one-loop --output bl0.txt; then
      if ! grep -v '^#' bl0.txt | awk 'NF { if ($13 != 0 || $15 != 0 || $17 != 0 || !($9 > 0)) bad = 1; n++ }
             END { exit bad || n != 4 }'; then
        fail "[$launch] bispectrum --one-loop at fNL = 0: B112II, B122II, B113II not 0 (or B222 not > 0)"
      elif ! grep -q '^# kir_source: none needed at fNL = 0' bl0.txt; then
        fail "[$launch] bispectrum --one-loop at fNL = 0: the missing cutoff is not recorded"
      else
        pass "[$launch] bispectrum --one-loop at fNL = 0 without --kir"
      fi
    else
      fail "[$launch] bispectrum --one-loop at fNL = 0 without --kir: exit status $?"; cat "$work/logs/stderr"
    fi
  fi

  # one-loop bispectrum at the effective triangles of a measurement: --kir defaults to 2 pi / box (200)
  rm -f bfl.h5
  if run "$launch" theory bispectrum --from meas.h5 --one-loop --output bfl.txt --overwrite; then
    if ! grep -qx '# kir: 0.031415927' bfl.txt; then
      fail "[$launch] bispectrum --from --one-loop: kir is not 2 pi / box_size"
    elif [ "$(data_rows bfl.txt)" -ne "$measured_rows" ] || [ "$(field_counts bfl.txt)" != "23 " ]; then
      fail "[$launch] bispectrum --from --one-loop: $(data_rows bfl.txt) rows, field counts $(field_counts bfl.txt), expected $measured_rows x 23"
    elif ! grep -q 'one loop, .* triangles on rank 0' "$work/logs/stderr"; then
      fail "[$launch] bispectrum --from --one-loop: no progress line on stderr"
    else
      pass "[$launch] bispectrum --from --one-loop ($measured_rows rows)"
    fi
  else
    fail "[$launch] bispectrum --from --one-loop: exit status $?"; cat "$work/logs/stderr"
  fi

  # bispectrum at the effective triangles of a measurement
  rm -f bf.txt
  if run "$launch" theory bispectrum --from meas.h5 --output bf.txt; then
    got_i123=$(grep -v '^#' bf.txt | awk 'NF { print $1, $2, $3 }')
    if ! grep -qx '# columns: i1 i2 i3 k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle' bf.txt; then
      fail "[$launch] bispectrum --from: column header"
    elif [ "$(data_rows bf.txt)" -ne "$measured_rows" ] || [ "$(field_counts bf.txt)" != "11 " ]; then
      fail "[$launch] bispectrum --from: $(data_rows bf.txt) rows, field counts $(field_counts bf.txt), expected $measured_rows x 11"
    elif [ "$got_i123" != "$measured_i123" ]; then
      fail "[$launch] bispectrum --from: i1 i2 i3 differ from the measurement's"
    elif ! grep -qx '# z: 0' bf.txt; then
      fail "[$launch] bispectrum --from: z not taken from the measurement"
    elif ! grep -qx '# from_kind: measurement' bf.txt; then
      fail "[$launch] bispectrum --from: kind of file not recorded"
    else
      pass "[$launch] bispectrum --from ($measured_rows rows)"
    fi
  else
    fail "[$launch] bispectrum --from: exit status $?"; cat "$work/logs/stderr"
  fi

  # The tree level averaged over the measurement's own bins: B0_bin, B112_bin and their sum on the
  # same rows, near but not equal to the values at the effective triangles (the first bins here are
  # 3 k_f wide at 1.5-4.5 k_f, where B112's average is up to twice its value at the effective triangle)
  rm -f bb.txt
  if run "$launch" theory bispectrum --from meas.h5 --fnl 100 --template equilateral --bin-average --output bb.txt; then
    if ! grep -qx '# columns: i1 i2 i3 k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle B0_bin B112_bin B_tree_bin' bb.txt; then
      fail "[$launch] bispectrum --from --bin-average: column header"
    elif [ "$(data_rows bb.txt)" -ne "$measured_rows" ] || [ "$(field_counts bb.txt)" != "14 " ]; then
      fail "[$launch] bispectrum --from --bin-average: $(data_rows bb.txt) rows, field counts $(field_counts bb.txt)"
    elif ! grep -v '^#' bb.txt | awk '{ r = $12 / $7; s = $13 / $8; if (!(r > 0.5 && r < 1.5 && s > 0.5 && s < 2.5)) bad = 1
           if (r != 1 && s != 1) moved = 1; if (($14 - $12 - $13)^2 > (1e-8 * $14)^2) bad = 1 } END { exit bad || !moved }'; then
      fail "[$launch] bispectrum --from --bin-average: B0_bin/B0 not in (0.5, 1.5), B112_bin/B112 not in (0.5, 2.5), either equal to 1, or B_tree_bin != their sum"
    else
      pass "[$launch] bispectrum --from --bin-average"
    fi
  else
    fail "[$launch] bispectrum --from --bin-average: exit status $?"; cat "$work/logs/stderr"
  fi
done

# The one-loop table is the same computed by 1 and 2 ranks (each k is evaluated by one rank alone).
if cmp -s <(grep -v '^#' p1_plain.txt) <(grep -v '^#' p1_2.txt); then
  pass "power --one-loop: same table at 1 and 2 ranks"
else
  fail "power --one-loop: the tables at 1 and 2 ranks differ"
fi

# The one-loop bispectrum is the same computed by 1 and 2 ranks (each triangle by one rank alone).
if cmp -s <(grep -v '^#' bl_plain.txt) <(grep -v '^#' bl_2.txt); then
  pass "bispectrum --one-loop: same table at 1 and 2 ranks"
else
  fail "bispectrum --one-loop: the tables at 1 and 2 ranks differ"
fi

# HDF5 output (docs/conventions.md: Theory T.h5): an HDF5 file (signature \x89HDF) for *.h5, text otherwise.
rm -f b.h5 p.h5
if run 2 theory bispectrum --triangles tri.txt --z 0 --fnl 100 --output b.h5 &&
   run plain theory power --z 0 --kmin 0.01 --kmax 0.3 --nk 5 --one-loop --output p.h5; then
  if [ "$(head -c 4 b.h5 | od -An -c | tr -d ' ')" = "211HDF" ] && [ "$(head -c 4 p.h5 | od -An -c | tr -d ' ')" = "211HDF" ]; then
    pass "bispectrum and power --output *.h5 write HDF5"
  else
    fail "--output *.h5 did not write an HDF5 file"
  fi
else
  fail "--output *.h5: exit status $?"; cat "$work/logs/stderr"
fi

# --template: equilateral B0 equals local B0 on the equilateral rows, and is smaller on the squeezed one.
rm -f be.txt
if run plain theory bispectrum --triangles tri.txt --z 0 --fnl 100 --template equilateral --output be.txt; then
  if paste <(grep -v '^#' b.txt) <(grep -v '^#' be.txt) |
     awk 'NR == 1 || NR == 4 { if (($4 / $12 - 1) ^ 2 > 1e-16) bad = 1 } NR == 2 { if (!($12 < 0.5 * $4)) bad = 1 } END { exit bad }'; then
    pass "bispectrum --template equilateral"
  else
    fail "bispectrum --template equilateral: B0 not as expected against local"
  fi
else
  fail "bispectrum --template equilateral: exit status $?"; cat "$work/logs/stderr"
fi

# --from the output of `bispec combine` (docs/conventions.md: Realization suites), when the program has it: z and fnl from the file.
if "$bispec" combine --help > /dev/null 2>&1; then
  made=yes
  for seed in 1 2; do
    for f in 0 100; do
      "$bispec" measure --input snap.hdf5 --ngrid 32 --fnl "$f" --seed "$seed" --output "m_${seed}_$f.h5" --quiet \
        > "$work/logs/measure" 2>&1 || made=no
    done
  done
  rm -f bc.txt
  if [ "$made" = yes ] && "$bispec" combine --output combined.h5 m_1_0.h5 m_1_100.h5 m_2_0.h5 m_2_100.h5 \
       > "$work/logs/combine" 2>&1; then
    if ! run plain theory bispectrum --from combined.h5 --output bc.txt; then
      fail "bispectrum --from a combined file: exit status $?"; cat "$work/logs/stderr"
    elif ! grep -qx '# from_kind: combined' bc.txt || ! grep -qx '# fnl: 100' bc.txt || ! grep -qx '# z: 0' bc.txt; then
      fail "bispectrum --from a combined file: kind, fnl or z not taken from the file"
    elif [ "$(field_counts bc.txt)" != "11 " ] || ! grep -v '^#' bc.txt | awk '$7 > 0 { n++ } END { exit !(n > 0) }'; then
      fail "bispectrum --from a combined file: expected 11 columns and B0 > 0"
    else
      pass "bispectrum --from a combined file ($(data_rows bc.txt) rows)"
    fi
  else
    echo "SKIP bispectrum --from a combined file: could not make one"; cat "$work/logs/combine" 2> /dev/null
  fi
else
  echo "SKIP bispectrum --from a combined file: this bispec has no combine"
fi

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
printf 'previous HDF5 file, must survive\n' > existing.h5
printf '0.1 0.1 0.1\n0.1 0.1 0.5\n' > open.txt
printf '20 20 20\n' > big.txt
# Redshift space (--rsd): Kaiser's P0 P2 P4 P6 beside P_lin, with P2/P0 = (4f/3 + 4f^2/7)/(1 + 2f/3 + f^2/5),
# P0/P_lin = 1 + 2f/3 + f^2/5 and P6 = 0 for the header's f; and the bispectrum multipole columns, with the
# equilateral row's l = 2 and l = 6 equal on its three legs.
rm -f rsd_p.txt rsd_b.txt
if run plain theory power --z 0.5 --kmin 0.01 --kmax 0.2 --nk 5 --rsd --output rsd_p.txt; then
  f=$(awk '$2 == "f:" { print $3 }' rsd_p.txt)
  if ! grep -qx '# columns: k P_lin P_nowiggle P0 P2 P4 P6' rsd_p.txt; then
    fail "power --rsd: column header"
  elif ! grep -v '^#' rsd_p.txt | awk -v f="$f" '{ r = $5 / $4; e = (4*f/3 + 4*f*f/7) / (1 + 2*f/3 + f*f/5);
         m = $4 / $2; em = 1 + 2*f/3 + f*f/5; q = $6 / $2; eq = 8*f*f/35
         if ((r/e - 1)^2 > 1e-14 || (m/em - 1)^2 > 1e-14 || (q/eq - 1)^2 > 1e-14 || $7 != 0) bad = 1 } END { exit bad }'; then
    fail "power --rsd: P0 P2 P4 P6 are not Kaiser's for f = $f"
  else
    pass "power --rsd (Kaiser multipoles, f = $f)"
  fi
else
  fail "power --rsd: exit status $?"; cat "$work/logs/stderr"
fi
if run plain theory bispectrum --z 0 --fnl 100 --triangles tri.txt --rsd --output rsd_b.txt; then
  if ! grep -qx '# columns: k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle B0_1 B2_1 B2_2 B2_3 B4_1 B4_2 B4_3 B6_1 B6_2 B6_3' rsd_b.txt; then
    fail "bispectrum --rsd: column header"
  elif ! grep -v '^#' rsd_b.txt | awk 'NR == 1 { if ((($11 - $10) / $10)^2 > 1e-18 || (($12 - $10) / $10)^2 > 1e-18 || !($9 > $6)) bad = 1
                                            if ((($17 - $16) / $16)^2 > 1e-18 || (($18 - $16) / $16)^2 > 1e-18 || $16 == 0) bad = 1 }
         END { exit bad || NR != 4 }'; then
    fail "bispectrum --rsd: the equilateral row's quadrupoles or l = 6 differ between legs, or B0_1 <= B_tree"
  else
    pass "bispectrum --rsd (multipole columns)"
  fi
else
  fail "bispectrum --rsd: exit status $?"; cat "$work/logs/stderr"
fi

for launch in plain 2; do
  check_command "$launch" "one-loop bispectrum at fNL != 0 without --kir" "--kir" theory bispectrum --triangles tri.txt --z 0 --fnl 100 --one-loop --output new.txt
  check_command "$launch" "--kir without --one-loop" "--kir" theory bispectrum --triangles tri.txt --z 0 --kir 0.004 --output new.txt
  check_command "$launch" "one loop with a non-local template" "--one-loop" theory bispectrum --triangles tri.txt --z 0 --one-loop --kir 0.004 --template equilateral --output new.txt
  check_command "$launch" "one loop beyond its k range" "outside" theory bispectrum --triangles big.txt --z 0 --one-loop --kir 0.004 --output new.txt
  check_command "$launch" "one loop below its k range" "--kmin" theory power --z 0 --kmin 1e-6 --kmax 1 --nk 4 --one-loop --output new.txt
  check_command "$launch" "unknown template" "folded" theory bispectrum --triangles tri.txt --z 0 --template folded --output new.txt
  check_command "$launch" "existing HDF5 output" "existing.h5" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --one-loop --output existing.h5
  check_command "$launch" "unknown option" "--bogus" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --bogus 1 --output new.txt
  check_command "$launch" "option of another action" "--kmin" theory summary --z 0 --kmin 0.01
  check_command "$launch" "unknown action" "spectrum" theory spectrum --z 0
  check_command "$launch" "missing --z" "--z" theory power --kmin 0.01 --kmax 1 --nk 4 --output new.txt
  check_command "$launch" "malformed number" "--nk" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4x --output new.txt
  check_command "$launch" "existing output" "existing.txt" theory power --z 0 --kmin 0.01 --kmax 1 --nk 4 --output existing.txt
  check_command "$launch" "triangle that does not close" "open.txt:2" theory bispectrum --triangles open.txt --z 0 --output new.txt
  check_command "$launch" "bin average of a triangle table" "--bin-average" theory bispectrum --triangles tri.txt --z 0 --bin-average --output new.txt
  check_command "$launch" "both inputs" "--triangles" theory bispectrum --triangles tri.txt --from meas.h5 --z 0 --output new.txt
  check_command "$launch" "missing measurement" "no_such.h5" theory bispectrum --from no_such.h5 --output new.txt
  check_command "$launch" "unknown transfer" "eh99" theory summary --z 0 --transfer eh99
done

finish theory_cli
