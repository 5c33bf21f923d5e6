// Threads inside a rank (docs/conventions.md: Performance options --threads) change only the order of the sums: the bispectrum of
// one field with 1, 2 and 3 threads agrees to round-off, and the exact counts agree exactly.
#include <gtest/gtest.h>
#include <mpi.h>

#include "bispec/core/threads.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

TEST(Threads, ResultsDoNotDependOnTheThreadCount) {
  const int n = 32;
  const Binning binning = make_binning(n, 400.0, 3.0, 0.0, 0.0, false);
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  SlabField<double> delta(layout);
  testing::fill_quadratic_field(delta, 21, 0.4);
  forward_transform_normalised(delta, MPI_COMM_WORLD);
  const auto triangles = make_triangles(binning, true);
  const ShellModes shells = collect_shell_modes(layout, binning);

  std::vector<std::vector<double>> sums;
  std::vector<TriangleGeometry> geometry;
  for (int threads : {1, 2, 3}) {
    set_threads(threads);
    sums.push_back(bispectrum_mode_sums(delta, binning, shells, triangles, Precision::Single, MPI_COMM_WORLD));
    geometry.push_back(compute_triangle_geometry(layout, binning, shells, triangles, MPI_COMM_WORLD));
  }
  set_threads(1);
  for (std::size_t k = 1; k < sums.size(); ++k)
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      EXPECT_EQ(geometry[k].ntri[t], geometry[0].ntri[t]);
      EXPECT_NEAR(geometry[k].cos12_eff[t], geometry[0].cos12_eff[t], 1e-12);
      if (geometry[0].ntri[t] > 0) {
        EXPECT_NEAR(sums[k][t] / sums[0][t], 1.0, 1e-6) << "triangle " << t;
      }
    }
}

TEST(Threads, AnExplicitCountIsKept) {
  EXPECT_EQ(resolve_threads(3, MPI_COMM_WORLD), 3);
  EXPECT_GE(resolve_threads(0, MPI_COMM_WORLD), 1);
}

}  // namespace
}  // namespace bispec
