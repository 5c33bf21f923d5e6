#pragma once
// `bispec theory summary|power|bispectrum` (docs/conventions.md: Theory). Tree-level predictions are computed and written
// on rank 0 (they take well under a second); the one-loop power spectrum is spread over the ranks by k,
// the one-loop bispectrum by triangle, and gathered on rank 0. Errors are raised on every rank together.
#include <mpi.h>

#include "bispec/theory/theory_params.hpp"

namespace bispec {

// Collective. `params` must have passed validate() on every rank. summary prints `name: value` lines
// on rank 0's stdout; power and bispectrum write params.output (text, or HDF5 for *.h5) through a
// temporary file and a rename.
void run_theory(const TheoryParams& params, MPI_Comm comm);

}  // namespace bispec
