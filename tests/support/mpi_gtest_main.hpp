#pragma once
// A GoogleTest main for binaries that use MPI: initialises MPI and FFTW-MPI, lets rank 0 print the
// usual report and every other rank only its failures (prefixed "[rank R]", so that a failure on
// rank 1 is seen, not just its exit status), and makes every rank's failure count (mpiexec returns
// non-zero if any rank fails).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <string>

#include "bispec/fft/slab_fft.hpp"

namespace bispec::testing {

// The failures of a rank other than 0: each failed assertion with its file and line, each failed
// test, and a summary line if any failed. Written with one fprintf per line, so that lines of
// different ranks do not interleave mid-line.
class RankFailurePrinter : public ::testing::EmptyTestEventListener {
 public:
  explicit RankFailurePrinter(int rank) : prefix_("[rank " + std::to_string(rank) + "] ") {}

  void OnTestPartResult(const ::testing::TestPartResult& result) override {
    if (!result.failed()) return;
    const char* file = result.file_name() ? result.file_name() : "unknown file";
    std::fprintf(stderr, "%s%s:%d: Failure\n", prefix_.c_str(), file, result.line_number());
    const std::string message = result.message();
    std::size_t start = 0;
    while (start < message.size()) {
      const std::size_t end = message.find('\n', start);
      const std::string line =
          message.substr(start, end == std::string::npos ? std::string::npos : end - start);
      std::fprintf(stderr, "%s%s\n", prefix_.c_str(), line.c_str());
      if (end == std::string::npos) break;
      start = end + 1;
    }
    std::fflush(stderr);
  }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (!info.result()->Failed()) return;
    std::fprintf(stderr, "%s[  FAILED  ] %s.%s\n", prefix_.c_str(), info.test_suite_name(), info.name());
    std::fflush(stderr);
  }

  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    if (unit.failed_test_count() == 0) return;
    std::fprintf(stderr, "%s%d of %d test(s) FAILED on this rank\n", prefix_.c_str(),
                 unit.failed_test_count(), unit.test_to_run_count());
    std::fflush(stderr);
  }

 private:
  std::string prefix_;
};

}  // namespace bispec::testing

#define BISPEC_MPI_GTEST_MAIN                                                        \
  int main(int argc, char** argv) {                                                  \
    MPI_Init(&argc, &argv);                                                          \
    int bispec_rank = 0;                                                             \
    MPI_Comm_rank(MPI_COMM_WORLD, &bispec_rank);                                     \
    ::testing::InitGoogleTest(&argc, argv);                                          \
    if (bispec_rank != 0) {                                                          \
      auto& listeners = ::testing::UnitTest::GetInstance()->listeners();             \
      delete listeners.Release(listeners.default_result_printer());                  \
      listeners.Append(new ::bispec::testing::RankFailurePrinter(bispec_rank));      \
    }                                                                                \
    int bispec_result = 0;                                                           \
    {                                                                                \
      bispec::FftwMpiSession fftw_session;                                           \
      bispec_result = RUN_ALL_TESTS();                                               \
    }                                                                                \
    int bispec_any = 0;                                                              \
    MPI_Allreduce(&bispec_result, &bispec_any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD); \
    MPI_Finalize();                                                                  \
    return bispec_any;                                                               \
  }
