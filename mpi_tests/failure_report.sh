#!/usr/bin/env bash
# A failed assertion on rank 1 is shown, prefixed with the rank, and fails the run.
# Usage: failure_report.sh LAUNCHER bispec_mpi_tests
#   LAUNCHER: the build's bispec-mpiexec, which adds the flags this MPI and this user need.
set -uo pipefail
launcher=$1 binary=$2
output=$("$launcher" -np 2 "$binary" --gtest_also_run_disabled_tests \
  --gtest_filter='FailureReport.DISABLED_FailsOnRankOneOnly' 2>&1)
status=$?
fail() {
  echo "failure_report: $1"
  echo "---- output of the run:"
  echo "$output"
  exit 1
}
[ "$status" -ne 0 ] || fail "a failure on rank 1 exited with status 0"
grep -q '^\[rank 1\] .*test_failure_report\.cpp:[0-9]*: Failure$' <<<"$output" || fail "no '[rank 1] FILE:LINE: Failure' line"
grep -q '^\[rank 1\] the failure rank 1 must report$' <<<"$output" || fail "rank 1's message is not shown"
grep -q '^\[rank 1\] \[  FAILED  \] FailureReport\.DISABLED_FailsOnRankOneOnly$' <<<"$output" ||
  fail "no '[rank 1] [  FAILED  ] TEST' line"
grep -q '^\[rank 1\] 1 of 1 test(s) FAILED on this rank$' <<<"$output" || fail "no summary line from rank 1"
if grep -q '^\[rank 0\]' <<<"$output"; then fail "rank 0, which passed, reported a failure"; fi
echo "failure_report: rank 1's failure is shown with its rank"
