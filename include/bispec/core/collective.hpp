#pragma once
// Turning an error raised on some ranks into the same error on every rank, so that no rank is left
// waiting in a collective while another has given up.
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"

namespace bispec {

// Runs `work` on every rank of `comm`. If it throws bispec::Error (or std::exception) on any rank,
// every rank throws a bispec::Error carrying the message of the lowest failing rank. Collective.
void collective_try(MPI_Comm comm, const std::function<void()>& work);

// Collective: true on every rank if `local_ok` is false on any rank.
bool any_rank_failed(MPI_Comm comm, bool local_ok);

// Collective: rank 0's `value` on every rank.
void broadcast_from_root(bool& value, MPI_Comm comm);
void broadcast_from_root(int& value, MPI_Comm comm);
void broadcast_from_root(std::string& value, MPI_Comm comm);
void broadcast_from_root(std::vector<int>& values, MPI_Comm comm);
void broadcast_from_root(std::vector<double>& values, MPI_Comm comm);

// Collective: `decide` runs on rank 0 only and every rank returns its result (an error it throws is
// every rank's, as with collective_try). For any choice read from the file system, the environment
// or the clock: each rank's own view of those can differ (node-local folders, a file appearing
// between two ranks' looks, a job launcher that exports a variable to some ranks only), and ranks
// that branch differently meet in mismatched collectives.
template <class T, class Decide>
T root_decides(MPI_Comm comm, Decide&& decide) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  T value{};
  collective_try(comm, [&] {
    if (rank == 0) value = decide();
  });
  broadcast_from_root(value, comm);
  return value;
}

}  // namespace bispec
