#!/bin/bash
# One bispectrum measurement of one snapshot with bispec (SPEC §6).
# Submit: sbatch jobscripts/measure.slurm /path/to/snap_005 results/snap_005_bk.h5
#
# Sizing: the shell fields dominate memory. Peak per rank is about
#   N^2 (N+2) / ranks * (24 n_bins + 16) bytes
# with n_bins ~ N/(3 dk) bispectrum shells (27 at N = 256, dk = 3): ~11 GB in total at N = 256,
# ~180 GB at N = 512 (56 shells). Spread it over enough nodes. Ranks must not exceed N (slabs along x).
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
bispec=${BISPEC:-$SLURM_SUBMIT_DIR/build/bin/bispec}

# module load openmpi fftw hdf5   # site-specific: the MPI, FFTW-MPI and parallel HDF5 bispec was built with

srun "$bispec" measure \
  --input "$input" \
  --ngrid "${NGRID:-512}" \
  --mas "${MAS:-pcs}" --interlace \
  --dk 3 \
  --output "$output" \
  --text "${output%.h5}.txt"
