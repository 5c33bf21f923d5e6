#!/bin/bash
# Submits the whole realization suite: suite_array.slurm with one task per member (the count from
# `bispec suite --list-members`), then combine.slurm to run once every task has succeeded.
# Run it on the login node, from the repository root:
#     bash jobscripts/submit_suite.sh                        # the paper's suite, jobscripts/suite.ini
#     SUITE=my_suite.ini bash jobscripts/submit_suite.sh     # your own configuration
# Extra arguments go to both sbatch calls, e.g. `--account=myproject --partition=standard`.
# SUITE, SUITE_DIR, BISPEC, MPIRUN, PYTHON, PLOT are passed on to the jobs (sbatch exports the
# environment by default); MAX_PARALLEL=N limits the array to N tasks at a time.
set -euo pipefail
repo=${BISPEC_REPO:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
export BISPEC_REPO=$repo
bispec=${BISPEC:-$repo/build/bin/bispec}
export SUITE=${SUITE:-$repo/jobscripts/suite.ini}
output_dir=()
[ -n "${SUITE_DIR:-}" ] && output_dir=(--output-dir "$SUITE_DIR")

members=$("$bispec" suite --config "$SUITE" "${output_dir[@]}" --list-members | awk '$1 == "members:" { print $2 }')
if ! [[ "$members" =~ ^[0-9]+$ ]] || [ "$members" -eq 0 ]; then
  echo "submit_suite: no member count from '$bispec suite --config $SUITE --list-members'" >&2
  exit 1
fi
range=0-$((members - 1))${MAX_PARALLEL:+%$MAX_PARALLEL}
array_job=$(sbatch --parsable --array="$range" "$@" "$repo/jobscripts/suite_array.slurm")
array_job=${array_job%%;*}   # "jobid;cluster" on federated clusters
combine_job=$(sbatch --parsable --dependency=afterok:"$array_job" "$@" "$repo/jobscripts/combine.slurm")
echo "submit_suite: $members members as array job $array_job (tasks $range);" \
     "combine job ${combine_job%%;*} runs after all of them succeed"
echo "submit_suite: watch with: squeue -u \$USER; results in the suite's output-dir (see $SUITE)"
