#include "bispec/core/threads.hpp"

#include <fftw3.h>
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>

namespace bispec {

int resolve_threads(int requested, MPI_Comm comm) {
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks_on_node = 1;
  MPI_Comm_size(node, &ranks_on_node);
  MPI_Comm_free(&node);
  if (requested > 0) return requested;
  if (const char* env = std::getenv("OMP_NUM_THREADS"); env && std::atoi(env) > 0) return std::atoi(env);
  cpu_set_t mask;
  CPU_ZERO(&mask);
  const int allowed = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : 1;
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  const int fair_share = static_cast<int>(std::max(1L, online / std::max(1, ranks_on_node)));
  return std::max(1, std::min(allowed, fair_share));
}

void set_threads(int threads) {
  omp_set_num_threads(threads);
  fftw_plan_with_nthreads(threads);
  fftwf_plan_with_nthreads(threads);
}

}  // namespace bispec
