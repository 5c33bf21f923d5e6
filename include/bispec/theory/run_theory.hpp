#pragma once
// `bispec theory summary|power|bispectrum` (docs/conventions.md: Theory). Tree-level predictions are computed and written
// on rank 0 (they take well under a second); the one-loop power spectrum is spread over the ranks by k,
// the one-loop bispectrum by triangle, and gathered on rank 0. Errors are raised on every rank together.
#include <mpi.h>

#include <vector>

#include "bispec/theory/one_loop_bispectrum.hpp"
#include "bispec/theory/theory_params.hpp"

namespace bispec {

// The one-loop bispectrum's 3-D integrals of one set of triangles at one redshift, kept between
// `theory bispectrum --one-loop` runs of one model (cosmology, transfer) so that a run at another
// redshift scales them by the growth factor (growth_scaled) instead of integrating again: the suite
// evaluates the same effective triangles at each of its redshifts. Each rank holds the rows it
// evaluated (rank r: rows i ≡ r mod ranks), so the cache is for one communicator.
struct OneLoopIntegralCache {
  bool filled = false;
  double z = 0, fnl = 0, k_ir = 0;
  int resolution = 0, ranks = 0;
  std::vector<TriangleSides> triangles;
  std::vector<OneLoopBispectrumTerms> integrals;  // per row; only this rank's rows are set
};

// Collective. `params` must have passed validate() on every rank. summary prints `name: value` lines
// on rank 0's stdout; power and bispectrum write params.output (text, or HDF5 for *.h5) through a
// temporary file and a rename. With `loop_cache`, a one-loop bispectrum reuses the integrals it
// holds when the triangles, fNL, k_ir and resolution are the same (the log says so), else it
// integrates and leaves its own integrals there.
void run_theory(const TheoryParams& params, MPI_Comm comm, OneLoopIntegralCache* loop_cache = nullptr);

}  // namespace bispec
