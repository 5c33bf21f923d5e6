#!/bin/bash
# One bispectrum measurement of one snapshot with bispec (docs/conventions.md: Command line).
# Submit: sbatch jobscripts/measure.slurm /path/to/snap_005 results/snap_005_bk.h5
# (from the repository root, so that the default BISPEC is found; or set BISPEC).
#
# Sizing: peak memory per rank is the largest of (bispec prints its own estimate before allocating)
#   particles:  the 8 N^2 (N+2) / ranks mesh (twice with interlacing) + one chunk of particles, 32 bytes
#               each for a float Gadget snapshot (as read, as exchanged, an index); a chunk is at most
#               2^24 particles, or what --memory-budget leaves room for
#   bispectrum: N^2 (N+2) / ranks * (4 n_bins + 12) bytes (single-precision shells; 8 n_bins + 16 in double)
#   the first run on a grid and binning (triangle counts, then cached): N^3 / ranks * (3 n_bins + 24) bytes
# with n_bins ~ N/(3 dk) bispectrum shells (27 at N = 256, dk = 3): in total about 2 GB for the shells at
# N = 256 and 32 GB at N = 512 (56 shells); the particles add at most 0.5 GB per rank. Spread it over
# enough nodes. Ranks must not exceed N (slabs along x).
#
# Environment (all optional; `sbatch --export=ALL,NGRID=256 ...` or set them before sbatch):
#   BISPEC     the program                  (default: build/bin/bispec of the submit directory)
#   MPIRUN     how to start the ranks        (default: srun; e.g. "mpirun -np 64")
#   NGRID      FFT mesh per side             (default: 512)
#   MAS        mass assignment               (default: pcs)
#   INTERLACE  yes or no                     (default: yes)
#   DK         shell width in units of k_f   (default: 3, as in the paper)
#   FNL, SEED  label the output when the snapshot header lacks them (e.g. a Gadget-4 output)
#   SHOT_NOISE auto, poisson or none         (default: auto, i.e. none for `bispec ics` snapshots, which
#              carry a lattice flag, and Poisson 1/n for any other particles: right for particles
#              sampled from a Poisson process, not for an N-body run started from a lattice, whose
#              outputs lack the flag: use none there (docs/conventions.md: Estimators); bispec
#              warns when P_shot exceeds the measured power in some shell)
#SBATCH --job-name=bispec-measure
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --mem=0
#SBATCH --time=02:00:00
#SBATCH --output=bispec-%j.log

set -euo pipefail
input=${1:?usage: sbatch measure.slurm SNAPSHOT OUTPUT.h5}
output=${2:?usage: sbatch measure.slurm SNAPSHOT OUTPUT.h5}
bispec=${BISPEC:-${SLURM_SUBMIT_DIR:-.}/build/bin/bispec}
# MPIRUN may hold several words ("mpirun -np 4"): split it into an array.
read -r -a mpirun <<< "${MPIRUN:-srun}"

# module load openmpi fftw hdf5   # site-specific: the MPI, FFTW-MPI and parallel HDF5 bispec was built with

interlace=()
case "${INTERLACE:-yes}" in yes | true | 1) interlace=(--interlace) ;; esac
labels=()
[ -n "${FNL:-}" ] && labels+=(--fnl "$FNL")
[ -n "${SEED:-}" ] && labels+=(--seed "$SEED")

"${mpirun[@]}" "$bispec" measure \
  --input "$input" \
  --ngrid "${NGRID:-512}" \
  --mas "${MAS:-pcs}" "${interlace[@]}" \
  --dk "${DK:-3}" \
  --shot-noise "${SHOT_NOISE:-auto}" \
  "${labels[@]}" \
  --output "$output" \
  --text "${output%.h5}.txt"
