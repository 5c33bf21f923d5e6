#!/usr/bin/env bash
# End-to-end error behaviour of `bispec measure` (docs/conventions.md: Command line), as a plain process and at 1 and 2 ranks:
# every bad invocation must exit non-zero within 20 s, print exactly one line on stderr that starts
# with "bispec:" and names the offending file or option, and leave the directory as it was (no
# output file, no temporary file, an existing output byte for byte unchanged).
# Usage: bash cli_errors.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"

# Files the cases refer to; an unknown key on line 3 of the config file.
printf '[measure]\nngrid = 16\nngird = 16\n' > bad_key.ini
printf 'previous result, must survive\n' > existing.h5
printf 'previous table, must survive\n' > existing.txt

for launch in plain 1 2; do
  check "$launch" "unknown option" "--bogus" \
    --input snap_005 --ngrid 16 --output bk.h5 --bogus 1
  check "$launch" "unknown INI key" "bad_key.ini:3" \
    --config bad_key.ini --input snap_005 --output bk.h5
  check "$launch" "missing --input" "--input" \
    --ngrid 16 --output bk.h5
  check "$launch" "malformed number" "--ngrid" \
    --input snap_005 --ngrid 12abc --output bk.h5
  check "$launch" "nonexistent input" "no_such_snapshot.hdf5" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output bk.h5
  check "$launch" "existing output without --overwrite" "existing.h5" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output existing.h5
  check "$launch" "existing text output without --overwrite" "existing.txt" \
    --input no_such_snapshot.hdf5 --ngrid 16 --output bk.h5 --text existing.txt
done

finish cli_errors
