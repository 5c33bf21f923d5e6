// Choices read from the file system or the environment are rank 0's on every rank: a rank that
// decided from its own view would take another branch and leave the others in a mismatched
// collective (docs/conventions.md: Performance options).
#include <gtest/gtest.h>
#include <mpi.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "bispec/cli/commands.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/output/geometry_cache.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

using testing::rank_of;
using testing::size_of;

// A node-local cache: every rank has its own --cache-dir and only rank 1's holds the counts. The
// memory budget puts the counts (when not cached) and the bispectrum in shell groups, so a rank that
// trusted its own cache would plan other groups than rank 0 and the all-to-alls would not match
// (MPI_ERR_TRUNCATE at 2 ranks before rank 0 decided for all).
TEST(RankDecisions, CacheFilledOnRankOneOnly) {
  const int rank = rank_of(MPI_COMM_WORLD);
  if (size_of(MPI_COMM_WORLD) < 2) GTEST_SKIP() << "needs a rank 1";
  const std::string dir = testing::shared_temp_dir("bispec_rank_cache", MPI_COMM_WORLD);
  ASSERT_FALSE(dir.empty());
  const int n = 128;
  if (rank == 0)
    write_mesh_hdf5(dir + "/mesh.h5", "delta", n, 1000.0, testing::quadratic_field(11, n, 0.3), true);
  MPI_Barrier(MPI_COMM_WORLD);

  MeasureParams p;
  p.input = dir + "/mesh.h5";
  p.quiet = true;
  p.memory_budget_gb = 0.06;
  const std::string own_cache = dir + "/cache_rank" + std::to_string(rank);

  Measurement alone_result;
  // Rank 1 alone fills its cache (the budget is too small for one rank's whole mesh).
  MPI_Comm alone = MPI_COMM_NULL;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 1 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (alone != MPI_COMM_NULL) {
    MeasureParams fill = p;
    fill.memory_budget_gb = 0;
    fill.cache_dir = own_cache;
    EXPECT_NO_THROW(alone_result = run_measure(fill, alone));
    MPI_Comm_free(&alone);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const Binning binning = make_binning(n, 1000.0, 3.0, 0.0, 0.0, false);
  const std::string rank0_file =
      geometry_cache_file(dir + "/cache_rank0", binning, make_triangles(binning, false));
  if (rank == 1) {
    EXPECT_EQ(access(geometry_cache_file(own_cache, binning, make_triangles(binning, false)).c_str(), R_OK),
              0);
  }

  p.cache_dir = own_cache;
  const Measurement measured = run_measure(p, MPI_COMM_WORLD);
  // The same as rank 1 alone without groups: the same counts, B to the single-precision shells' round-off.
  if (rank == 1) {
    ASSERT_EQ(measured.bispectrum().size(), alone_result.bispectrum().size());
    double scale = 0;
    for (const double b : alone_result.bispectrum().B) scale = std::max(scale, std::abs(b));
    for (std::size_t t = 0; t < measured.bispectrum().size(); ++t) {
      EXPECT_EQ(measured.bispectrum().ntri[t], alone_result.bispectrum().ntri[t]) << t;
      EXPECT_NEAR(measured.bispectrum().B[t], alone_result.bispectrum().B[t], 1e-6 * scale) << t;
    }
  }
  // Rank 0 found no cache, so the counts were computed and stored in rank 0's folder.
  if (rank == 0) {
    EXPECT_EQ(access(rank0_file.c_str(), R_OK), 0) << rank0_file;
  }

  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

// The cache folder from the environment is rank 0's too: a rank whose launcher exported another
// BISPEC_CACHE_DIR still uses (and looks into) rank 0's.
TEST(RankDecisions, RootDecidesForEveryRank) {
  const int rank = rank_of(MPI_COMM_WORLD);
  const std::string mine = "/cache/of/rank" + std::to_string(rank);
  setenv("BISPEC_CACHE_DIR", mine.c_str(), 1);
  EXPECT_EQ(root_decides<std::string>(MPI_COMM_WORLD, [] { return resolve_cache_dir(""); }),
            "/cache/of/rank0");
  unsetenv("BISPEC_CACHE_DIR");

  // OMP_NUM_THREADS seen by rank 0 only sets every rank's thread count.
  const char* outer = std::getenv("OMP_NUM_THREADS");
  const std::string saved = outer ? outer : "";
  if (rank == 0)
    setenv("OMP_NUM_THREADS", "3", 1);
  else
    unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(resolve_threads(0, MPI_COMM_WORLD), 3);
  setenv("OMP_NUM_THREADS", rank == 0 ? "1" : "5", 1);
  EXPECT_EQ(resolve_threads(0, MPI_COMM_WORLD), 1);
  if (outer)
    setenv("OMP_NUM_THREADS", saved.c_str(), 1);
  else
    unsetenv("OMP_NUM_THREADS");

  // An error on rank 0 while deciding is every rank's.
  bool threw = false;
  try {
    (void)root_decides<int>(MPI_COMM_WORLD, []() -> int { throw Error("somewhere", "went wrong"); });
  } catch (const Error& e) {
    threw = std::string(e.what()).find("went wrong") != std::string::npos;
  }
  EXPECT_TRUE(threw);
}

// A folder each rank sees differently (here: each rank in its own working folder, as with node-local
// disks): rank 0's view decides. The output folder `out` and the transfer file exist only where
// rank 0 looks; the others' checks of them once refused the run.
TEST(RankDecisions, OutputFolderAndTransferFileAsRankZeroSeesThem) {
  const int rank = rank_of(MPI_COMM_WORLD);
  const std::string dir = testing::shared_temp_dir("bispec_rank_view", MPI_COMM_WORLD);
  ASSERT_FALSE(dir.empty());
  const int n = 16;
  if (rank == 0) {
    std::filesystem::create_directories(dir + "/zero/out");
    std::filesystem::create_directories(dir + "/other");
    write_mesh_hdf5(dir + "/zero/mesh.h5", "delta", n, 200.0, testing::quadratic_field(3, n, 0.3), true);
    std::ofstream table(dir + "/zero/T.txt");
    for (double k = 1e-4; k < 20; k *= 1.5) table << k << ' ' << 1 / (1 + (k / 0.05) * (k / 0.05)) << '\n';
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::filesystem::path start = std::filesystem::current_path();
  std::filesystem::current_path(dir + (rank == 0 ? "/zero" : "/other"));

  int status = -1;
  EXPECT_NO_THROW(status = run_command_line({"measure", "--input", dir + "/zero/mesh.h5", "--output",
                                             "out/m.h5", "--quiet", "--cache-dir", "none"},
                                            MPI_COMM_WORLD));
  EXPECT_EQ(status, 0);
  if (rank == 0) {
    EXPECT_TRUE(std::filesystem::exists("out/m.h5"));
  }

  std::unique_ptr<LinearPower> power;
  EXPECT_NO_THROW(power = ics_linear_power(CosmologyParams{}, "T.txt", MPI_COMM_WORLD));
  if (power) {
    // Every rank fitted rank 0's table: the same sigma8 everywhere.
    double sigma8[2] = {power->sigma8(0.0), -power->sigma8(0.0)};
    MPI_Allreduce(MPI_IN_PLACE, sigma8, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    EXPECT_EQ(sigma8[0], -sigma8[1]);
  }

  std::filesystem::current_path(start);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bispec
