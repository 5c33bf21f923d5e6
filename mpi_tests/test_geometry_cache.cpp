// The on-disk cache of triangle counts and effective triangles (docs/conventions.md: Performance options): written on the first
// run, read on the next (also at another rank count) with identical results, and a damaged or
// foreign cache file is recomputed and replaced rather than trusted.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "bispec/output/geometry_cache.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

// Geometry from the cache is bit-identical; B also is on the same communicator, and equal to
// round-off (`b_tolerance`, relative) on another rank count.
void expect_identical_geometry(const Measurement& a, const Measurement& b, double b_tolerance = 0) {
  ASSERT_EQ(a.bispectrum().size(), b.bispectrum().size());
  for (std::size_t t = 0; t < a.bispectrum().size(); ++t) {
    EXPECT_EQ(a.bispectrum().ntri[t], b.bispectrum().ntri[t]);
    EXPECT_DOUBLE_EQ(a.bispectrum().k1_eff[t], b.bispectrum().k1_eff[t]);
    EXPECT_DOUBLE_EQ(a.bispectrum().k3_eff[t], b.bispectrum().k3_eff[t]);
    EXPECT_DOUBLE_EQ(a.bispectrum().cos12_eff[t], b.bispectrum().cos12_eff[t]);
    if (b_tolerance == 0)
      EXPECT_DOUBLE_EQ(a.bispectrum().B[t], b.bispectrum().B[t]);
    else
      EXPECT_NEAR(a.bispectrum().B[t] / b.bispectrum().B[t], 1.0, b_tolerance);
  }
}

TEST(GeometryCache, WrittenReusedAndReplacedWhenDamaged) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string dir = testing::shared_temp_dir("bispec_cache", MPI_COMM_WORLD);
  const int n = 32;
  if (rank == 0) write_mesh_hdf5(dir + "/mesh.h5", "delta", n, 300.0, testing::quadratic_field(5, n, 0.3), true);
  MPI_Barrier(MPI_COMM_WORLD);

  MeasureParams p;
  p.input = dir + "/mesh.h5";
  p.quiet = true;
  p.cache_dir = dir + "/cache/nested";  // created on demand
  p.open_triangles = true;

  p.cache_dir = "none";
  const Measurement uncached = run_measure(p, MPI_COMM_WORLD);
  p.cache_dir = dir + "/cache/nested";
  const Measurement first = run_measure(p, MPI_COMM_WORLD);
  const Binning binning = make_binning(n, 300.0, 3.0, 0.0, 0.0, false);
  const std::string file = geometry_cache_file(p.cache_dir, binning, make_triangles(binning, true));
  int exists = rank == 0 ? static_cast<int>(access(file.c_str(), R_OK) == 0) : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, MPI_COMM_WORLD);
  ASSERT_TRUE(exists) << file;
  expect_identical_geometry(uncached, first);

  // A second run reads the cache: same rows. So does a run on one rank only.
  const Measurement second = run_measure(p, MPI_COMM_WORLD);
  expect_identical_geometry(first, second);
  MPI_Comm single = MPI_COMM_NULL;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &single);
  if (single != MPI_COMM_NULL) {
    expect_identical_geometry(first, run_measure(p, single), 1e-6);
    MPI_Comm_free(&single);
  }

  // Closed triangles only: another triangle list, another cache file.
  p.open_triangles = false;
  const Measurement closed = run_measure(p, MPI_COMM_WORLD);
  EXPECT_LT(closed.bispectrum().size(), first.bispectrum().size());
  p.open_triangles = true;

  // A damaged cache file is recomputed (same answer) and replaced by a valid one.
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::ofstream(file, std::ios::trunc) << "not an HDF5 file";
  MPI_Barrier(MPI_COMM_WORLD);
  expect_identical_geometry(first, run_measure(p, MPI_COMM_WORLD));
  MPI_Barrier(MPI_COMM_WORLD);
  Log quiet(MPI_COMM_WORLD, true);
  const auto reloaded = load_geometry(file, binning, make_triangles(binning, true), quiet, MPI_COMM_WORLD);
  ASSERT_TRUE(reloaded.has_value());
  EXPECT_EQ(reloaded->ntri.size(), first.bispectrum().size());
  // A file for other triangles is not trusted either.
  EXPECT_FALSE(load_geometry(file, binning, make_triangles(binning, false), quiet, MPI_COMM_WORLD).has_value());

  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(GeometryCache, LocationFollowsTheOptionAndEnvironment) {
  EXPECT_EQ(resolve_cache_dir("none"), "");
  EXPECT_EQ(resolve_cache_dir("off"), "");
  EXPECT_EQ(resolve_cache_dir("/some/dir"), "/some/dir");
  setenv("BISPEC_CACHE_DIR", "/from/env", 1);
  EXPECT_EQ(resolve_cache_dir(""), "/from/env");
  unsetenv("BISPEC_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(resolve_cache_dir(""), "/xdg/bispec");
  unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace bispec
