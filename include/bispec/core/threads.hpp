#pragma once
// Threads per rank (docs/conventions.md: Performance options --threads) for OpenMP loops and FFTW's planner.
#include <mpi.h>

namespace bispec {

// `requested` > 0 is taken as given. 0 means: $OMP_NUM_THREADS if set, else the cores this rank may
// run on (its CPU affinity), but no more than its fair share of the node's cores among the ranks of
// `comm` on that node, so that oversubscribed or unbound ranks do not pile threads onto the same
// cores. Collective (finds the ranks sharing the node).
int resolve_threads(int requested, MPI_Comm comm);

// Sets the thread count of OpenMP regions and of FFTW plans made from now on.
void set_threads(int threads);

}  // namespace bispec
