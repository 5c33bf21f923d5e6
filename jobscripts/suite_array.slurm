#!/bin/bash
# The realization suite as a SLURM array job: one array task per member (realization r, fNL) of
# `bispec suite` (docs/conventions.md: Realization suites). Each task makes its member's initial conditions from the member's seed,
# displaces them to every redshift of the suite and measures P(k) and B(k1,k2,k3) there, writing
# DIR/members/r{r}_fnl{0|+100|-100}/z{z}.h5. When every task has finished, combine.slurm averages
# the members (ratio, difference and even combination per realization, then mean and error on the
# mean) and draws the figures.
#
# How many tasks: one per member, numbered I = 0 .. n-1 (realization-major, fNL in the order
# 0, +f, -f). The count is the last line of
#     build/bin/bispec suite --config jobscripts/suite.ini --list-members     # ... "members: 24"
# i.e. realizations x 3 (x 2 with minus-fnl = no): 8 x 3 = 24 for the paper, so --array=0-23.
# Give a different range on the command line, which overrides the line below:
#     sbatch --array=0-$((n - 1)) jobscripts/suite_array.slurm
# Tasks beyond the last member exit at once with status 0, so a too-large range does no harm.
# `%4` after the range (--array=0-23%4) runs at most 4 tasks at a time, if your share is small.
# jobscripts/submit_suite.sh does all of this: it counts the members, submits this array and
# combine.slurm after it.
#
# Sizing, per task, for the paper's 1024^3 particles and ngrid 256 (estimates; measure on your
# machine with a smaller suite first): the initial conditions hold positions and velocities
# (24 bytes/particle, 26 GB) plus a few 1024^3 displacement and potential meshes (4-8 GB each),
# ~60-80 GB in all, spread over the ranks; the measurement at N = 256 needs ~11 GB more.
# Two 32-core nodes with >= 64 GB each are comfortable; one task takes of order 10-30 minutes.
# Ranks must not exceed the smaller of particles and ngrid per side (slabs along x).
#
# Environment (all optional; set before sbatch, which passes the environment on by default):
#   SUITE      the suite configuration          (default: jobscripts/suite.ini of the repository)
#   SUITE_DIR  results directory, overriding the configuration's output-dir
#   BISPEC     the program                      (default: build/bin/bispec of the repository)
#   MPIRUN     how to start the ranks           (default: srun; e.g. "mpirun -np 64")
#   BISPEC_REPO  the repository                 (default: the directory sbatch was run in)
#   MEMBER_INDEX the member, instead of SLURM_ARRAY_TASK_ID (to run one task by hand)
#SBATCH --job-name=bispec-suite
#SBATCH --array=0-23
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --mem=0
#SBATCH --time=02:00:00
#SBATCH --output=bispec-suite-%A_%a.log

set -euo pipefail
# Under sbatch this file is a copy in SLURM's spool directory, so the repository is where sbatch
# was run (SLURM_SUBMIT_DIR), unless BISPEC_REPO says otherwise; run by hand, it is this file's parent.
repo=${BISPEC_REPO:-${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}}
bispec=${BISPEC:-$repo/build/bin/bispec}
suite=${SUITE:-$repo/jobscripts/suite.ini}
index=${MEMBER_INDEX:-${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch, or set MEMBER_INDEX}}
read -r -a mpirun <<< "${MPIRUN:-srun}"
output_dir=()
[ -n "${SUITE_DIR:-}" ] && output_dir=(--output-dir "$SUITE_DIR")

# module load openmpi fftw hdf5   # site-specific: the MPI, FFTW-MPI and parallel HDF5 bispec was built with

# The member count, from the program itself. Started like the real run (on some systems an MPI
# program cannot start without srun on a compute node); only rank 0 prints.
listing=$("${mpirun[@]}" "$bispec" suite --config "$suite" "${output_dir[@]}" --list-members)
members=$(awk '$1 == "members:" { print $2 }' <<< "$listing")
if ! [[ "$members" =~ ^[0-9]+$ ]]; then
  echo "suite_array: could not read the member count from 'bispec suite --list-members'" >&2
  exit 1
fi
if [ "$index" -ge "$members" ]; then
  echo "suite_array: task $index: the suite has only $members members (0-$((members - 1))); nothing to do"
  exit 0
fi
# The member's line: "I r seed fnl".
echo "suite_array: member $(awk -v i="$index" '$1 == i { print "I=" $1, "realization " $2, "seed " $3, "fnl " $4 }' <<< "$listing")"

"${mpirun[@]}" "$bispec" suite --config "$suite" "${output_dir[@]}" --member-index "$index"
