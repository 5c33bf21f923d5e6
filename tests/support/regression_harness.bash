# Shared by the end-to-end error tests (sourced, not run by ctest): runs `bispec measure` and checks
# that it fails as SPEC §6 requires. Expects $bispec, $mpiexec, the array mpiexec_flags and $work
# (with $work/logs) to be set, and the current directory to be the run directory.
# Open MPI's mpirun adds its own multi-line notice when a rank exits non-zero; what is tested here is
# the program's output, so that notice is switched off (`mpirun -q` does the same by hand).
export OMPI_MCA_orte_execute_quiet=1
# Triangle-count caches go to the test's own folder, never to the user's cache.
export BISPEC_CACHE_DIR="$work/cache"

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


# finish NAME: prints the summary and exits with the right status.
finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$1: $failures case(s) failed"
    exit 1
  fi
  echo "$1: all cases passed"
}
