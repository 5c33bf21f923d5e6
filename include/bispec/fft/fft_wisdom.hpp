#pragma once
// Measured FFTW plans for the shell transforms, with the wisdom kept on disk.
//
// FFTW_ESTIMATE picks poor plans for the strided 1-D passes of the pruned shell transforms (up to 6x
// slower than FFTW_MEASURE at 256^3, docs/performance.md), but measuring costs seconds per grid. So
// shell transforms are measured once per machine, grid, precision and rank count and the wisdom is stored
// in the cache folder (the triangle-count cache's, docs/conventions.md: Performance options): rank 0 imports it and broadcasts it,
// after planning the ranks' wisdom is gathered and rank 0 writes it back (temporary name + rename,
// safe when array jobs race). A damaged wisdom file is ignored with a note and replaced.
#include <mpi.h>

#include <functional>
#include <string>

namespace bispec {

// How the shell transforms are planned: passed to each PrunedShellFft (and so to the stages that make
// them), never held process-wide, so that two transforms in one process may be planned differently.
struct FftPlanning {
  std::string wisdom_dir;  // "" (the default): no wisdom files, plans measured afresh in every run
  // Smallest grids whose shell-transform plans are measured (FFTW_ESTIMATE below): the strided
  // passes of each band, and the one c2r pass along z (docs/performance.md: ESTIMATE is as good for
  // the first below 256^3, 3x slower for the second at 128^3 on one rank).
  int measure_from = 256;
  int measure_c2r_from = 64;
  bool quiet = false;      // no notes on stdout
  int threads = 0;         // threads of the plans made (0: as set by set_threads)
};

// The wisdom file for `precision` ("double" or "float") and `ranks` ranks inside `dir`.
std::string fft_wisdom_file(const std::string& dir, const std::string& precision, int ranks);

// Collective: runs `plan` (which makes FFTW plans in precision T, with planning.threads if > 0)
// between reading the wisdom for this precision and rank count from planning.wisdom_dir (rank 0
// reads, every rank receives) and gathering what planning learnt, written back only when it learnt
// something. Without a folder it only runs `plan`.
template <class T>
void with_fft_wisdom(const FftPlanning& planning, MPI_Comm comm, const std::function<void()>& plan);

}  // namespace bispec
