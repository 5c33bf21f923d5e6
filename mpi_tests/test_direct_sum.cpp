// The FFT estimator (shell fields + triangle sums) against a brute-force sum over every pair of
// modes on a 32^3 mesh, at whatever rank count the binary runs on.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "direct_sum.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

constexpr int kN = 32;
constexpr double kBox = 500.0;
constexpr std::uint64_t kSeed = 7;
constexpr double kQuadratic = 0.4;

struct FftEstimate {
  Binning binning;
  std::vector<Triangle> triangles;
  PowerSpectrumTable power;
  TriangleGeometry geometry;
  std::vector<double> sums_single, sums_double;
};

FftEstimate run_fft_estimator(bool open) {
  FftEstimate e;
  e.binning = make_binning(kN, kBox, 3.0, 0.0, 0.0, false);
  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  SlabField<double> delta(layout);
  testing::fill_quadratic_field(delta, kSeed, kQuadratic);
  forward_transform_normalised(delta, MPI_COMM_WORLD);
  e.power = measure_power_spectrum(delta, e.binning, 0.0, MPI_COMM_WORLD);
  e.triangles = make_triangles(e.binning, open);
  const ShellModes shells = collect_shell_modes(layout, e.binning);
  e.geometry = compute_triangle_geometry(layout, e.binning, shells, e.triangles, MPI_COMM_WORLD);
  e.sums_single = bispectrum_mode_sums(delta, e.binning, shells, e.triangles, Precision::Single, MPI_COMM_WORLD);
  e.sums_double = bispectrum_mode_sums(delta, e.binning, shells, e.triangles, Precision::Double, MPI_COMM_WORLD);
  return e;
}

const testing::DirectSum& direct() {
  static const testing::DirectSum d(testing::quadratic_field(kSeed, kN, kQuadratic), kN);
  return d;
}

TEST(DirectSum, PowerSpectrumMatchesModeSum) {
  const FftEstimate e = run_fft_estimator(false);
  const double volume = kBox * kBox * kBox;
  ASSERT_EQ(e.power.size(), static_cast<std::size_t>(e.binning.n_power));
  for (int b = 0; b < e.binning.n_power; ++b) {
    const auto shell = direct().shell(1.5 + 3 * b, 4.5 + 3 * b);
    EXPECT_EQ(e.power.n_modes[b], static_cast<std::int64_t>(shell.size())) << "bin " << b;
    EXPECT_NEAR(e.power.P[b] / direct().power(shell, volume), 1.0, 1e-6) << "bin " << b;
    double keff = 0;
    for (const auto& m : shell) keff += std::sqrt(double(m.n2));
    EXPECT_NEAR(e.power.k_eff[b], keff / shell.size() * e.binning.kf(), 1e-9) << "bin " << b;
  }
}

void expect_triangles_match(bool open) {
  const FftEstimate e = run_fft_estimator(open);
  const double volume = kBox * kBox * kBox;
  ASSERT_FALSE(e.triangles.empty());
  int checked = 0;
  for (std::size_t t = 0; t < e.triangles.size(); ++t) {
    const Triangle& tri = e.triangles[t];
    const auto s1 = direct().shell(1.5 + 3 * tri.i, 4.5 + 3 * tri.i);
    const auto s2 = direct().shell(1.5 + 3 * tri.j, 4.5 + 3 * tri.j);
    const testing::DirectTriangle ref = direct().triangle(s1, s2, 1.5 + 3 * tri.l, 4.5 + 3 * tri.l);
    SCOPED_TRACE("triangle " + std::to_string(tri.i) + "," + std::to_string(tri.j) + "," + std::to_string(tri.l));
    ASSERT_EQ(e.geometry.ntri[t], ref.count);
    if (ref.count == 0) continue;
    ++checked;
    const double n = static_cast<double>(ref.count);
    EXPECT_NEAR(e.geometry.k1_eff[t], ref.q1 / n, 1e-9 * ref.q1 / n);
    EXPECT_NEAR(e.geometry.k2_eff[t], ref.q2 / n, 1e-9 * ref.q2 / n);
    EXPECT_NEAR(e.geometry.k3_eff[t], ref.q3 / n, 1e-9 * ref.q3 / n);
    EXPECT_NEAR(e.geometry.cos12_eff[t], ref.cos12 / n, 1e-9);
    const double b_ref = volume * volume * ref.sum_re / n;
    const double b_double = volume * volume * e.sums_double[t] / n;
    const double b_single = volume * volume * e.sums_single[t] / n;
    EXPECT_NEAR(b_double / b_ref, 1.0, 1e-9);
    EXPECT_NEAR(b_single / b_ref, 1.0, 1e-5);
  }
  EXPECT_GT(checked, 5);
}

TEST(DirectSum, ClosedTrianglesMatchBruteForce) { expect_triangles_match(false); }

TEST(DirectSum, OpenTrianglesMatchBruteForce) {
  expect_triangles_match(true);
  // With --open-triangles there are more bins than closed ones, e.g. (0, 0, 2).
  EXPECT_GT(make_triangles(make_binning(kN, kBox, 3.0, 0.0, 0.0, false), true).size(),
            make_triangles(make_binning(kN, kBox, 3.0, 0.0, 0.0, false), false).size());
}

}  // namespace
}  // namespace bispec
