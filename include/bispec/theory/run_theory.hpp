#pragma once
// `bispec theory summary|power|bispectrum` (SPEC §11): tree-level predictions, computed and written
// on rank 0 (they take well under a second), with errors raised on every rank together.
#include <mpi.h>

#include "bispec/theory/theory_params.hpp"

namespace bispec {

// Collective. `params` must have passed validate() on every rank. summary prints `name: value` lines
// on rank 0's stdout; power and bispectrum write params.output through a temporary file and a rename.
void run_theory(const TheoryParams& params, MPI_Comm comm);

}  // namespace bispec
