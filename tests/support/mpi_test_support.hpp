#pragma once
// Small helpers the MPI test suites share: rank and size, a temporary folder every rank knows, and
// gathering a per-rank vector on rank 0.
#include <mpi.h>
#include <stdlib.h>

#include <cstdio>
#include <string>
#include <vector>

namespace bispec::testing {

inline int rank_of(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

inline int size_of(MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  return size;
}

// A folder made by rank 0 under /tmp (named PREFIX_XXXXXX) and known to every rank; empty if it
// could not be made.
inline std::string shared_temp_dir(const std::string& prefix, MPI_Comm comm) {
  char buffer[256] = {0};
  if (rank_of(comm) == 0) {
    std::string pattern = "/tmp/" + prefix + "_XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) std::snprintf(buffer, sizeof buffer, "%s", pattern.c_str());
  }
  MPI_Bcast(buffer, sizeof buffer, MPI_CHAR, 0, comm);
  return buffer;
}

// Every rank's values, concatenated in rank order on rank 0 (empty elsewhere).
inline std::vector<double> gather_on_root(const std::vector<double>& local, MPI_Comm comm) {
  const int size = size_of(comm);
  int count = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size), 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < size; ++r)
    offsets[static_cast<std::size_t>(r)] =
        offsets[static_cast<std::size_t>(r - 1)] + counts[static_cast<std::size_t>(r - 1)];
  std::vector<double> all(rank_of(comm) == 0 ? static_cast<std::size_t>(offsets.back() + counts.back()) : 0);
  MPI_Gatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, comm);
  return all;
}

}  // namespace bispec::testing
