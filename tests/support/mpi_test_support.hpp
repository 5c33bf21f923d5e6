#pragma once
// Small helpers the MPI test suites share: rank and size, a temporary folder every rank knows, and
// gathering a per-rank vector on rank 0.
#include <mpi.h>
#include <stdlib.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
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

// A GoogleTest fixture owning a folder made by rank 0 (shared_temp_dir) and known to every rank,
// removed by rank 0 after every rank is done with it.
class SharedTempDirTest : public ::testing::Test {
 protected:
  explicit SharedTempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = shared_temp_dir(prefix_, comm_);
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override {
    MPI_Barrier(comm_);
    if (root() && !dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (std::filesystem::path(dir_) / name).string(); }
  bool root() const { return rank_of(comm_) == 0; }

  MPI_Comm comm_ = MPI_COMM_WORLD;
  std::string dir_;

 private:
  std::string prefix_;
};

}  // namespace bispec::testing
