// The scatter of the bispectrum of Gaussian fields against the Gaussian variance of paper
// eq. 29 / docs/conventions.md: Estimators, over 40 realizations of white noise on a 64^3 mesh with Δk = 2 k_f.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

TEST(GaussianVariance, ScatterOfBMatchesVarGauss) {
  constexpr int kN = 64;
  constexpr int kRealizations = 40;
  const double box = 1000.0;
  const Binning binning = make_binning(kN, box, 2.0, 0.0, 0.0, false);
  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  const std::vector<Triangle> triangles = make_triangles(binning, false);
  const ShellModes shells = collect_shell_modes(layout, binning);
  const TriangleGeometry geometry = compute_triangle_geometry(layout, binning, shells, triangles, MPI_COMM_WORLD);

  const std::size_t nt = triangles.size();
  std::vector<double> sum_b(nt, 0), sum_b2(nt, 0), sum_var(nt, 0);
  SlabField<double> delta(layout);
  for (int r = 0; r < kRealizations; ++r) {
    testing::fill_quadratic_field(delta, 1000 + r, 0.0);  // pure Gaussian white noise
    forward_transform_normalised(delta, MPI_COMM_WORLD);
    const PowerSpectrumTable power = measure_power_spectrum(delta, binning, 0.0, MPI_COMM_WORLD);
    const auto sums = bispectrum_mode_sums(delta, binning, shells, triangles, Precision::Single, MPI_COMM_WORLD);
    const BispectrumTable table = assemble_bispectrum(triangles, binning, geometry, sums, power, ShotNoise{});
    ASSERT_EQ(table.size(), nt);
    for (std::size_t t = 0; t < nt; ++t) {
      sum_b[t] += table.B[t];
      sum_b2[t] += table.B[t] * table.B[t];
      sum_var[t] += table.var_gauss[t];
    }
  }
  // Mean over bins of (sample variance / mean var_gauss), by shape.
  double ratio[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
  for (std::size_t t = 0; t < nt; ++t) {
    const double mean = sum_b[t] / kRealizations;
    const double sample_var = (sum_b2[t] - kRealizations * mean * mean) / (kRealizations - 1);
    const int s = symmetry_factor(triangles[t]);
    const int shape = s == 6 ? 0 : s == 2 ? 1 : 2;
    ratio[shape] += sample_var / (sum_var[t] / kRealizations);
    ++count[shape];
  }
  for (int s = 0; s < 3; ++s) ratio[s] /= count[s];
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("var(B)/var_gauss over %d realizations: equilateral %.3f (%d bins), isosceles %.3f (%d), "
                "scalene %.3f (%d)\n",
                kRealizations, ratio[0], count[0], ratio[1], count[1], ratio[2], count[2]);
  ASSERT_GE(count[1], 20);
  ASSERT_GE(count[2], 20);
  EXPECT_NEAR(ratio[1], 1.0, 0.10);
  EXPECT_NEAR(ratio[2], 1.0, 0.10);
}

}  // namespace
}  // namespace bispec
