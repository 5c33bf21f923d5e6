#!/usr/bin/env bash
# End-to-end error behaviour of `bispec measure` (SPEC §6), as a plain process and at 1 and 2 ranks:
# every bad invocation must exit non-zero within 20 s, print exactly one line on stderr that starts
# with "bispec:" and names the offending file or option, and leave the directory as it was (no
# output file, no temporary file, an existing output byte for byte unchanged).
# Usage: bash cli_errors.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
bispec=$(realpath "$1")
mpiexec=$2
# CMake may hand over its list form ("--oversubscribe;--allow-run-as-root").
read -r -a mpiexec_flags <<< "${3//;/ }"

# Open MPI's mpirun adds its own multi-line notice when a rank exits non-zero; what is tested here is
# the program's output, so that notice is switched off (`mpirun -q` does the same by hand).
export OMPI_MCA_orte_execute_quiet=1

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/run" "$work/logs"
cd "$work/run" || exit 1

# Files the cases refer to; an unknown key on line 3 of the config file.
printf '[measure]\nngrid = 16\nngird = 16\n' > bad_key.ini
printf 'previous result, must survive\n' > existing.h5
printf 'previous table, must survive\n' > existing.txt

# Names and checksums of everything in the run directory, hidden files included.
directory_state() { find . -type f -exec md5sum {} + | sort -k 2; }

failures=0
# check LAUNCH LABEL NEEDLE ARGS... : runs `bispec measure ARGS...`, LAUNCH is "plain" or a rank count.
check() {
  local launch=$1 label=$2 needle=$3
  shift 3
  local -a launcher=()
  [ "$launch" = plain ] || launcher=("$mpiexec" "${mpiexec_flags[@]}" -np "$launch")
  local before after status problem=""
  before=$(directory_state)
  timeout 20 "${launcher[@]}" "$bispec" measure "$@" > "$work/logs/stdout" 2> "$work/logs/stderr"
  status=$?
  after=$(directory_state)
  local lines first
  lines=$(grep -c '' "$work/logs/stderr")
  first=$(head -n 1 "$work/logs/stderr")
  if [ "$status" -eq 124 ]; then
    problem="did not finish within 20 s"
  elif [ "$status" -eq 0 ]; then
    problem="exit status 0"
  elif [ "$lines" -ne 1 ]; then
    problem="$lines lines on stderr, expected 1"
  elif [ "${first#bispec:}" = "$first" ]; then
    problem="stderr line does not start with 'bispec:'"
  elif ! grep -qF -- "$needle" "$work/logs/stderr"; then
    problem="stderr does not name '$needle'"
  elif [ "$before" != "$after" ]; then
    problem="the directory changed: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | tr '\n' ' ')"
  fi
  if [ -z "$problem" ]; then
    echo "PASS [$launch] $label: $first"
  else
    echo "FAIL [$launch] $label: $problem (exit status $status)"
    sed 's/^/    stderr: /' "$work/logs/stderr"
    failures=$((failures + 1))
  fi
}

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

if [ "$failures" -ne 0 ]; then
  echo "cli_errors: $failures case(s) failed"
  exit 1
fi
echo "cli_errors: all cases passed"
