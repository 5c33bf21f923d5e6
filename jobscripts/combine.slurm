#!/bin/bash
# After suite_array.slurm: combine the members of the suite at each redshift (docs/conventions.md: Realization suites: per
# realization ratio B(+f)/B(0), difference B(+f) - B(0) and even combination
# [B(+f) + B(-f) - 2B(0)]/2, then their mean and error on the mean over the realizations), write
# the shape-set and theory tables, and draw the paper's figures with scripts/plot_suite.py.
#
# Submit it so that it starts only when every array task has succeeded:
#     jobid=$(sbatch --parsable jobscripts/suite_array.slurm)      # prints e.g. 123456
#     sbatch --dependency=afterok:$jobid jobscripts/combine.slurm
# For an array job, afterok:123456 waits for all its tasks and runs only if every one exited 0
# (a failed task leaves this job pending with reason DependencyNeverSatisfied: fix it, rerun the
# task with `sbatch --array=I jobscripts/suite_array.slurm`, then `scancel` this job and submit it
# again). jobscripts/submit_suite.sh does both submissions. Combining can also be rerun at any
# time (e.g. after adding realizations): `sbatch jobscripts/combine.slurm`.
#
# Results (DIR = the suite's output-dir): DIR/combined/z{z}.h5 and the tables beside them, and the
# figures DIR/plots/bispectrum_{equilateral,isosceles,squeezed,generic1,generic2}.png, power.png.
# Combining reads the member files only: one core and a few GB are plenty.
#
# Environment (all optional):
#   SUITE      the suite configuration          (default: jobscripts/suite.ini of the repository)
#   SUITE_DIR  results directory, overriding the configuration's output-dir
#   BISPEC     the program                      (default: build/bin/bispec of the repository)
#   MPIRUN     how to start the ranks           (default: srun)
#   PYTHON     Python 3 with Debian's python3-h5py and python3-matplotlib (default: python3)
#   PLOT       yes or no: draw the figures      (default: yes)
#   PLOT_FORMAT  png, pdf, svg ...              (default: png)
#   PLOT_OPTIONS more options of scripts/plot_suite.py, e.g. "--dpi 300"
#   BISPEC_REPO  the repository                 (default: the directory sbatch was run in)
#SBATCH --job-name=bispec-combine
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --mem=8G
#SBATCH --time=00:30:00
#SBATCH --output=bispec-combine-%j.log

set -euo pipefail
repo=${BISPEC_REPO:-${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}}
bispec=${BISPEC:-$repo/build/bin/bispec}
suite=${SUITE:-$repo/jobscripts/suite.ini}
read -r -a mpirun <<< "${MPIRUN:-srun}"
output_dir=()
[ -n "${SUITE_DIR:-}" ] && output_dir=(--output-dir "$SUITE_DIR")

# module load openmpi fftw hdf5   # site-specific

"${mpirun[@]}" "$bispec" suite --config "$suite" "${output_dir[@]}" --combine-only

case "${PLOT:-yes}" in no | false | 0) exit 0 ;; esac

# The results directory: SUITE_DIR, else the configuration's output-dir (as the program resolves
# it: a relative one is relative to the configuration's folder).
dir=${SUITE_DIR:-}
if [ -z "$dir" ]; then
  dir=$(awk -F'=' '
    /^[[:space:]]*\[/ { section = $0; gsub(/[][[:space:]]/, "", section); next }
    (section == "" || section == "suite") && $1 ~ /^[[:space:]]*output-dir[[:space:]]*$/ {
      value = $2; sub(/[[:space:]]+[#;].*$/, "", value); gsub(/^[[:space:]]+|[[:space:]]+$/, "", value); print value }' "$suite")
  if [ -z "$dir" ]; then
    echo "combine: no output-dir in $suite and no SUITE_DIR: cannot find the results to plot" >&2
    exit 1
  fi
  case $dir in /*) ;; *) dir=$(dirname "$suite")/$dir ;; esac
fi
read -r -a plot_options <<< "${PLOT_OPTIONS:-}"
# --bispec: the power-spectrum theory (and any missing table) is computed with the same program.
if ! "${PYTHON:-python3}" "$repo/scripts/plot_suite.py" "$dir" --bispec "$bispec" --format "${PLOT_FORMAT:-png}" \
     "${plot_options[@]}"; then
  echo "combine: the combined files are in $dir/combined, but the figures failed; after fixing the" \
       "problem above, draw them with: ${PYTHON:-python3} scripts/plot_suite.py $dir" >&2
  exit 1
fi
