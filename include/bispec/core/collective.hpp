#pragma once
// Turning an error raised on some ranks into the same error on every rank, so that no rank is left
// waiting in a collective while another has given up.
#include <mpi.h>

#include <functional>

#include "bispec/core/error.hpp"

namespace bispec {

// Runs `work` on every rank of `comm`. If it throws bispec::Error (or std::exception) on any rank,
// every rank throws a bispec::Error carrying the message of the lowest failing rank. Collective.
void collective_try(MPI_Comm comm, const std::function<void()>& work);

// Collective: true on every rank if `local_ok` is false on any rank.
bool any_rank_failed(MPI_Comm comm, bool local_ok);

}  // namespace bispec
