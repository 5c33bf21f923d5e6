// A test that fails on rank 1 only, run on purpose by mpi_tests/failure_report.sh (it is disabled in
// ordinary runs): the report must show that failure, prefixed with the rank, not only a non-zero exit.
#include <gtest/gtest.h>

#include "mpi_test_support.hpp"

namespace bispec {
namespace {

TEST(FailureReport, DISABLED_FailsOnRankOneOnly) {
  const int rank = testing::rank_of(MPI_COMM_WORLD);
  EXPECT_NE(rank, 1) << "the failure rank 1 must report";
}

}  // namespace
}  // namespace bispec
