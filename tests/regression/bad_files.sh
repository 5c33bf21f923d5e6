#!/usr/bin/env bash
# End-to-end behaviour of `bispec measure` on damaged or unsuitable input files and impossible
# settings, as a plain process and at 1 and 2 ranks: each must end every rank within 20 s with one
# `bispec:` line naming the file or option, and leave the run directory unchanged. A valid run of the
# same snapshot at 1 and 2 ranks must succeed and give the same table.
# Usage: bash bad_files.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# A valid 16^3-particle snapshot, and damaged copies of it.
if ! "$bispec" example --particles 16 --box 100 --output valid > "$work/logs/example" 2>&1; then
  echo "FAIL: could not write the example snapshot"; cat "$work/logs/example"; exit 1
fi
head -c 4000 valid.hdf5 > truncated.hdf5
: > empty.hdf5
printf 'not a snapshot\n' > notes.txt
printf 'previous result, must survive\n' > kept.h5

for launch in plain 1 2; do
  check "$launch" "truncated HDF5 file" "truncated.hdf5" --input truncated.hdf5 --ngrid 16 --output bk.h5
  check "$launch" "empty file" "empty.hdf5" --input empty.hdf5 --ngrid 16 --output bk.h5
  check "$launch" "not a snapshot" "notes.txt" --input notes.txt --ngrid 16 --output bk.h5
  check "$launch" "snapshot read as a mesh" "valid.hdf5" --input valid.hdf5 --format mesh-hdf5 --output bk.h5
  check "$launch" "kmax above N k_f/3" "--kmax" --input valid.hdf5 --ngrid 16 --kmax 5 --output bk.h5
  check "$launch" "odd grid" "--ngrid" --input valid.hdf5 --ngrid 15 --output bk.h5
  check "$launch" "output folder missing" "no_such_dir" --input valid.hdf5 --ngrid 16 --output no_such_dir/bk.h5
  check "$launch" "valid input, existing output" "kept.h5" --input valid.hdf5 --ngrid 16 --output kept.h5
  check "$launch" "valid input, output is the input" "valid.hdf5" --input valid.hdf5 --ngrid 16 --output valid.hdf5 --overwrite
done

# Cross-spectra: inputs whose boxes differ, a combination naming an input that is not given, and a
# third input without a second.
if ! "$bispec" example --particles 16 --box 200 --output other_box > "$work/logs/example" 2>&1; then
  echo "FAIL: could not write the second example snapshot"; cat "$work/logs/example"; exit 1
fi
for launch in plain 1 2; do
  check "$launch" "inputs whose boxes differ" "other_box.hdf5" \
    --input valid.hdf5 --input2 other_box.hdf5 --ngrid 16 --output bk.h5
  check "$launch" "unknown combination letter" "--combinations" \
    --input valid.hdf5 --input2 valid.hdf5 --combinations AAB,ABX --ngrid 16 --output bk.h5
  check "$launch" "--shapes with several inputs" "--shapes" \
    --input valid.hdf5 --input2 valid.hdf5 --shapes --ngrid 16 --output bk.h5
  check "$launch" "--input3 without --input2" "--input3" \
    --input valid.hdf5 --input3 valid.hdf5 --ngrid 16 --output bk.h5
done

# Positive control: the valid snapshot measures at 1 and 2 ranks to the same rows.
for ranks in 1 2; do
  if timeout 60 "$mpiexec" "${mpiexec_flags[@]}" -np "$ranks" "$bispec" measure --quiet --input valid.hdf5 \
       --ngrid 16 --output "ok_$ranks.h5" --text "ok_$ranks.txt" > "$work/logs/ok" 2>&1 && [ -s "ok_$ranks.h5" ]; then
    echo "PASS [$ranks] valid snapshot measured"
  else
    echo "FAIL [$ranks] valid snapshot did not measure"; cat "$work/logs/ok"; failures=$((failures + 1))
  fi
done
# Row values (the header names the rank count, so compare from the first table row on) to 6 digits.
rows() { grep -v '^#' "$1" | awk 'NF { for (i = 1; i <= NF; ++i) printf "%.6g ", $i; print "" }'; }
if [ "$(rows ok_1.txt)" = "$(rows ok_2.txt)" ] && [ -n "$(rows ok_1.txt)" ]; then
  echo "PASS 1 and 2 ranks give the same table"
else
  echo "FAIL 1 and 2 ranks give different tables"; failures=$((failures + 1))
fi

finish bad_files
