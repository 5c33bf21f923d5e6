#pragma once
// Measured FFTW plans for the shell transforms, with the wisdom kept on disk (issue 6).
//
// FFTW_ESTIMATE picks poor plans for the 3-D MPI c2r transforms at 256^3 (3-4x slower than
// FFTW_MEASURE on one rank, docs/performance.md), but measuring costs seconds per plan. So shell
// transforms are measured once per machine, grid, precision and rank count and the wisdom is stored
// in the cache folder (the triangle-count cache's, SPEC §12): rank 0 imports it and broadcasts it,
// after planning the ranks' wisdom is gathered and rank 0 writes it back (temporary name + rename,
// safe when array jobs race). A damaged wisdom file is ignored with a note and replaced.
#include <mpi.h>

#include <string>

#include "bispec/fft/slab_fft.hpp"

namespace bispec {

struct FftPlanning {
  std::string wisdom_dir;  // "" (the default): no wisdom files, shell transforms use FFTW_ESTIMATE
  int measure_from = 256;  // smallest grid planned with FFTW_MEASURE (below it measuring does not pay)
  bool quiet = false;      // no notes on stdout
};

// Process-wide planning settings; measure.cpp sets them once from --cache-dir (resolved: "" when
// `none`) and --quiet, before any shell transform is planned.
void set_fft_planning(const FftPlanning& planning);
const FftPlanning& fft_planning();
// Shorthand for set_fft_planning with the default threshold.
void set_fft_wisdom_dir(const std::string& dir, bool quiet = false);

// The wisdom file for `precision` ("double" or "float") and `ranks` ranks inside `dir`.
std::string fft_wisdom_file(const std::string& dir, const std::string& precision, int ranks);

// Collective: the inverse transform for shell fields of `scratch`'s layout, planned on `scratch`
// (its contents are destroyed): measured with wisdom when a wisdom folder is set and the grid is at
// least measure_from, else FFTW_ESTIMATE.
template <class T>
SlabFft<T> make_shell_fft(SlabField<T>& scratch, MPI_Comm comm);

extern template SlabFft<float> make_shell_fft<float>(SlabField<float>&, MPI_Comm);
extern template SlabFft<double> make_shell_fft<double>(SlabField<double>&, MPI_Comm);

}  // namespace bispec
