// The FFT estimator (shell fields + triangle sums) against a brute-force sum over every pair of
// modes on a 32^3 mesh, at whatever rank count the binary runs on; and its legs (shells/leg.hpp):
// cross-spectra of independent fields, weighted legs and the multipoles about a line of sight on a
// 24^3 mesh.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/multipoles.hpp"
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

// Three independent fields A, B, C on a 24^3 mesh, each a white field with a quadratic term.
constexpr int kCrossN = 24;
constexpr std::uint64_t kCrossSeeds[3] = {21, 22, 23};

struct CrossFields {
  SlabLayout layout = make_slab_layout(kCrossN, MPI_COMM_WORLD);
  Binning binning = make_binning(kCrossN, kBox, 2.0, 0.0, 0.0, false);  // edges 1, 3, 5, 7 k_f
  std::vector<Triangle> triangles = make_triangles(binning, false);
  ShellModes shells = collect_shell_modes(layout, binning);
  std::vector<SlabField<double>> delta;
  CrossFields() {
    for (const std::uint64_t seed : kCrossSeeds) {
      delta.emplace_back(layout);
      testing::fill_quadratic_field(delta.back(), seed, kQuadratic);
      forward_transform_normalised(delta.back(), MPI_COMM_WORLD);
    }
  }
  Leg leg(int input) const { return {&delta[static_cast<std::size_t>(input)], ModeWeight()}; }
};

const testing::DirectSum& cross_direct(int input) {
  static const testing::DirectSum d[3] = {
      {testing::quadratic_field(kCrossSeeds[0], kCrossN, kQuadratic), kCrossN},
      {testing::quadratic_field(kCrossSeeds[1], kCrossN, kQuadratic), kCrossN},
      {testing::quadratic_field(kCrossSeeds[2], kCrossN, kQuadratic), kCrossN}};
  return d[input];
}

std::vector<testing::DirectMode> shell_of(int bin) { return cross_direct(0).shell(1.0 + 2 * bin, 3.0 + 2 * bin); }

TEST(DirectSum, CrossPowerMatchesModeSum) {
  const CrossFields f;
  const double volume = kBox * kBox * kBox;
  const PowerSpectrumTable p = measure_cross_power(f.delta[0], f.delta[1], f.binning, 0.0, MPI_COMM_WORLD);
  const PowerSpectrumTable auto_a = measure_power_spectrum(f.delta[0], f.binning, 0.0, MPI_COMM_WORLD);
  for (int b = 0; b < f.binning.n_power; ++b) {
    const auto shell = shell_of(b);
    const double ref = cross_direct(0).cross_power(cross_direct(1), shell, volume);
    // Independent fields: P_AB scatters around 0, so compare with the scale of P_AA.
    EXPECT_NEAR(p.P[b], ref, 1e-6 * auto_a.P[b]) << "bin " << b;
    EXPECT_EQ(p.n_modes[b], static_cast<std::int64_t>(shell.size()));
    EXPECT_NEAR(auto_a.P[b], cross_direct(0).power(shell, volume), 1e-6 * auto_a.P[b]);
  }
}

// Several mode weights in one pass give, value for value, the tables of one call per weight (the
// multipoles of every order come from that pass).
TEST(DirectSum, CrossPowerOfSeveralWeightsInOnePassEqualsOneCallEach) {
  const CrossFields f;
  const std::vector<ModeWeight> weights = {legendre_weight(2, 2), ModeWeight(), legendre_weight(4, 0),
                                           legendre_weight(6, 1)};
  const double p_shot = 3.5;
  const std::vector<PowerSpectrumTable> together =
      measure_cross_power(f.delta[0], f.delta[1], f.binning, p_shot, MPI_COMM_WORLD, weights);
  ASSERT_EQ(together.size(), weights.size());
  for (std::size_t w = 0; w < weights.size(); ++w) {
    const PowerSpectrumTable alone =
        measure_cross_power(f.delta[0], f.delta[1], f.binning, p_shot, MPI_COMM_WORLD, weights[w]);
    EXPECT_EQ(together[w].P, alone.P) << weights[w].name();
    EXPECT_EQ(together[w].k_eff, alone.k_eff) << weights[w].name();
    EXPECT_EQ(together[w].n_modes, alone.n_modes) << weights[w].name();
    EXPECT_EQ(together[w].k_lo, alone.k_lo) << weights[w].name();
  }
  EXPECT_NE(together[0].P, together[1].P);  // the weights do act
}

// B_XYZ for the products listed (legs of i1, i2, i3 from inputs X, Y, Z) against the direct sum
// over the same mode triples, in both precisions.
TEST(DirectSum, CrossBispectraMatchModeSums) {
  const CrossFields f;
  const std::vector<std::array<int, 3>> combos = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 1, 2}, {0, 0, 0}};
  std::vector<LegTriple> products;
  for (const auto& c : combos) products.push_back({f.leg(c[0]), f.leg(c[1]), f.leg(c[2])});
  const auto sums_double = bispectrum_mode_sums(products, f.layout, f.binning, f.shells, f.triangles,
                                                Precision::Double, MPI_COMM_WORLD);
  const auto sums_single = bispectrum_mode_sums(products, f.layout, f.binning, f.shells, f.triangles,
                                                Precision::Single, MPI_COMM_WORLD);
  // The auto product through the legs equals the auto-bispectrum's own sums exactly.
  const std::vector<double> auto_sums = bispectrum_mode_sums(f.delta[0], f.binning, f.shells, f.triangles,
                                                             Precision::Double, MPI_COMM_WORLD);
  EXPECT_EQ(sums_double.back(), auto_sums);
  int checked = 0;
  for (std::size_t t = 0; t < f.triangles.size(); ++t) {
    const Triangle& tri = f.triangles[t];
    for (std::size_t c = 0; c < combos.size(); ++c) {
      const auto& x = combos[c];
      const testing::DirectTriangle ref = cross_direct(x[0]).cross_triangle(
          cross_direct(x[1]), cross_direct(x[2]), shell_of(tri.i), shell_of(tri.j), 1.0 + 2 * tri.l, 3.0 + 2 * tri.l);
      if (ref.count == 0) continue;
      // The scale of the sums: a cross sum of independent fields may be near zero.
      const double scale = std::sqrt(static_cast<double>(ref.count)) * 1e-3 + std::abs(ref.sum_re);
      SCOPED_TRACE("triangle " + std::to_string(tri.i) + "," + std::to_string(tri.j) + "," + std::to_string(tri.l) +
                   " combination " + std::to_string(c));
      EXPECT_NEAR(sums_double[c][t], ref.sum_re, 1e-6 * scale);
      EXPECT_NEAR(sums_single[c][t], ref.sum_re, 1e-4 * scale);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

// An anisotropic weight on one leg (μ² along z, as a line-of-sight weight would be): the weighted
// bispectrum sums and the weighted effective triangle, for which cell folding must not be used,
// against the direct sum with the same weights.
TEST(DirectSum, WeightedLegsMatchModeSums) {
  const CrossFields f;
  const ModeWeight mu2 = ModeWeight::anisotropic(
      "mu_z^2", [](const ModeVector& n) { return static_cast<double>(n.nz * n.nz) / (n.norm * n.norm); });
  const ModeWeight k = ModeWeight::k();
  EXPECT_TRUE(k.is_isotropic());
  EXPECT_FALSE(mu2.is_isotropic());
  const Leg weighted{&f.delta[0], mu2}, plain = f.leg(0), other = f.leg(1);
  const auto sums = bispectrum_mode_sums({{plain, weighted, other}, {weighted, plain, plain}}, f.layout, f.binning,
                                         f.shells, f.triangles, Precision::Double, MPI_COMM_WORLD);
  const TriangleGeometry geometry = compute_triangle_geometry(f.layout, f.binning, f.shells, f.triangles,
                                                              MPI_COMM_WORLD, 0, {ModeWeight(), mu2, k});
  const TriangleGeometry unit = compute_triangle_geometry(f.layout, f.binning, f.shells, f.triangles, MPI_COMM_WORLD);
  const testing::DirectWeight none;
  const testing::DirectWeight mu2_ref = [](int x, int y, int z) {
    return static_cast<double>(z * z) / static_cast<double>(x * x + y * y + z * z);
  };
  const testing::DirectWeight k_ref = [](int x, int y, int z) { return std::sqrt(double(x * x + y * y + z * z)); };
  int checked = 0;
  for (std::size_t t = 0; t < f.triangles.size(); ++t) {
    const Triangle& tri = f.triangles[t];
    const auto s1 = shell_of(tri.i), s2 = shell_of(tri.j);
    const double lo3 = 1.0 + 2 * tri.l, hi3 = 3.0 + 2 * tri.l;
    const auto& a = cross_direct(0);
    const testing::DirectTriangle r0 = a.cross_triangle(a, cross_direct(1), s1, s2, lo3, hi3, none, mu2_ref);
    const testing::DirectTriangle r1 = a.cross_triangle(a, a, s1, s2, lo3, hi3, mu2_ref);
    const testing::DirectTriangle g = a.cross_triangle(a, a, s1, s2, lo3, hi3, none, mu2_ref, k_ref);
    if (r0.count == 0) continue;
    SCOPED_TRACE("triangle " + std::to_string(tri.i) + "," + std::to_string(tri.j) + "," + std::to_string(tri.l));
    const double scale0 = std::sqrt(static_cast<double>(r0.count)) * 1e-3 + std::abs(r0.sum_re);
    EXPECT_NEAR(sums[0][t], r0.sum_re, 1e-6 * scale0);
    EXPECT_NEAR(sums[1][t], r1.sum_re, 1e-6 * std::abs(r1.sum_re));
    EXPECT_EQ(geometry.ntri[t], g.count);
    EXPECT_NEAR(geometry.k1_eff[t], g.q1 / g.weight, 1e-9 * g.q1 / g.weight);
    EXPECT_NEAR(geometry.k2_eff[t], g.q2 / g.weight, 1e-9 * g.q2 / g.weight);
    EXPECT_NEAR(geometry.k3_eff[t], g.q3 / g.weight, 1e-9 * g.q3 / g.weight);
    EXPECT_NEAR(geometry.cos12_eff[t], g.cos12 / g.weight, 1e-9);
    // The weights move the effective triangle, so the check sees them.
    if (std::abs(unit.k3_eff[t] - geometry.k3_eff[t]) > 1e-6) ++checked;
  }
  EXPECT_GT(checked, 5);
}

// The columns B{ell}_{j} of `table` (legs from inputs `legs` of CrossFields) against the direct sums
// with L_ell about `axis` on leg j, no shot noise; B0_1 = B. Returns the values checked.
int expect_multipoles_match(const CrossFields& f, const TriangleGeometry& geometry, const BispectrumTable& table,
                            const std::vector<MultipoleLeg>& multipoles, const std::array<int, 3>& legs, int axis) {
  const double volume = kBox * kBox * kBox;
  EXPECT_EQ(table.multipoles.at("B0_1"), table.B);
  std::size_t row = 0;
  int checked = 0;
  for (std::size_t t = 0; t < f.triangles.size(); ++t) {
    if (geometry.ntri[t] <= 0) continue;
    const Triangle& tri = f.triangles[t];
    SCOPED_TRACE("triangle " + std::to_string(tri.i) + "," + std::to_string(tri.j) + "," + std::to_string(tri.l));
    const auto s1 = shell_of(tri.i), s2 = shell_of(tri.j);
    const double lo3 = 1.0 + 2 * tri.l, hi3 = 3.0 + 2 * tri.l;
    for (const MultipoleLeg& m : multipoles) {
      std::array<testing::DirectWeight, 3> w;
      w[static_cast<std::size_t>(m.leg)] = testing::legendre_reference(m.ell, axis);
      const testing::DirectTriangle ref = cross_direct(legs[0]).cross_triangle(
          cross_direct(legs[1]), cross_direct(legs[2]), s1, s2, lo3, hi3, w[0], w[1], w[2]);
      EXPECT_EQ(ref.count, geometry.ntri[t]);
      const double norm = (2 * m.ell + 1) * volume * volume / static_cast<double>(ref.count);
      const double b_ref = norm * ref.sum_re;
      // A cross sum of independent fields may be near zero: the scale of CrossBispectraMatchModeSums.
      const double scale =
          norm * (std::sqrt(static_cast<double>(ref.count)) * 1e-3 + std::abs(ref.sum_re)) + std::abs(table.B[row]);
      EXPECT_NEAR(bispectrum_multipole(table, m.ell, m.leg)[row], b_ref, 1e-6 * scale)
          << "ell " << m.ell << " leg " << m.leg;
      EXPECT_EQ(bispectrum_multipole(table, m.ell, m.leg, MultipolePart::shot)[row], 0.0);
      ++checked;
    }
    ++row;
  }
  EXPECT_EQ(row, table.size());
  return checked;
}

// The multipoles (docs/conventions.md: Redshift space) about the x and z axes: P_ell =
// (2 ell + 1) V Σ |δ|^2 L_ell(mu) / M and B_ell with L_ell(mu) on each sorted leg against the direct
// sums with the same Legendre weight.
TEST(DirectSum, MultipolesMatchModeSums) {
  const CrossFields f;
  const double volume = kBox * kBox * kBox;
  const std::vector<int> ells = {0, 2, 4, 6};
  const auto& a = cross_direct(0);
  for (const int axis : {0, 2}) {
    SCOPED_TRACE("line of sight " + std::to_string(axis));
    PowerSpectrumTable power = measure_power_spectrum(f.delta[0], f.binning, 0.0, MPI_COMM_WORLD);
    add_power_multipoles(power, f.delta[0], f.binning, 0.0, axis, ells, MPI_COMM_WORLD);
    ASSERT_EQ(power.multipoles.at("P0").size(), power.P.size());
    for (int b = 0; b < f.binning.n_power; ++b) {
      EXPECT_EQ(power.multipoles.at("P0")[b], power.P[b]);
      const auto shell = shell_of(b);
      for (const int ell : {2, 4, 6}) {
        const double ref = (2 * ell + 1) * a.cross_power(a, shell, volume, testing::legendre_reference(ell, axis));
        EXPECT_NEAR(power_multipole(power, ell)[b], ref, 1e-6 * power.P[b]) << "bin " << b << " ell " << ell;
      }
    }

    const std::vector<MultipoleLeg> multipoles = bispectrum_multipoles(ells);
    ASSERT_EQ(multipoles.size(), 9u);
    const auto sums = bispectrum_mode_sums(multipole_products(f.delta[0], axis, multipoles), f.layout, f.binning,
                                           f.shells, f.triangles, Precision::Double, MPI_COMM_WORLD);
    const std::vector<double> plain = bispectrum_mode_sums(f.delta[0], f.binning, f.shells, f.triangles,
                                                           Precision::Double, MPI_COMM_WORLD);
    const TriangleGeometry geometry =
        compute_triangle_geometry(f.layout, f.binning, f.shells, f.triangles, MPI_COMM_WORLD);
    BispectrumTable table = assemble_bispectrum(f.triangles, f.binning, geometry, plain, power, ShotNoise{});
    add_bispectrum_multipoles(table, f.triangles, f.binning, geometry, ells, multipoles, sums, power, ShotNoise{});
    EXPECT_GT(expect_multipoles_match(f, geometry, table, multipoles, {0, 0, 0}, axis), 30);
  }
}

// The multipoles of cross-spectra (docs/conventions.md: Redshift space): P_ell of A×B and B_ell of
// the combinations AAB and ABC with L_ell on each sorted leg, through the legs' fields and the
// inputs' spectra, against the direct sums of Re(a b*) L_ell and of L_ell(mu_j) abc.
TEST(DirectSum, CrossMultipolesMatchModeSums) {
  const CrossFields f;
  const double volume = kBox * kBox * kBox;
  const std::vector<int> ells = {0, 2, 4, 6};
  const int axis = 2;
  // Three distinct tracers without shot noise: every P_xy and its multipoles.
  InputSpectra inputs;
  inputs.shot.assign(3, ShotNoise{});
  inputs.tracer = {0, 1, 2};
  inputs.power.assign(3, std::vector<PowerSpectrumTable>(3));
  for (std::size_t x = 0; x < 3; ++x)
    for (std::size_t y = x; y < 3; ++y) {
      PowerSpectrumTable& p = inputs.power[x][y];
      p = measure_cross_power(f.delta[x], f.delta[y], f.binning, 0.0, MPI_COMM_WORLD);
      add_power_multipoles(p, f.delta[x], f.delta[y], f.binning, 0.0, axis, ells, MPI_COMM_WORLD);
      inputs.power[y][x] = p;
    }
  const PowerSpectrumTable& ab = inputs.power[0][1];
  for (int b = 0; b < f.binning.n_power; ++b) {
    EXPECT_EQ(ab.multipoles.at("P0")[b], ab.P[b]);
    const auto shell = shell_of(b);
    for (const int ell : {2, 4, 6}) {
      const double ref = (2 * ell + 1) * cross_direct(0).cross_power(cross_direct(1), shell, volume,
                                                                     testing::legendre_reference(ell, axis));
      // Independent fields: P_AB,ell scatters around 0, so compare with the scale of P_AA.
      EXPECT_NEAR(power_multipole(ab, ell)[b], ref, 1e-6 * inputs.power[0][0].P[b])
          << "bin " << b << " ell " << ell;
    }
  }

  const std::vector<MultipoleLeg> multipoles = bispectrum_multipoles(ells);
  const TriangleGeometry geometry =
      compute_triangle_geometry(f.layout, f.binning, f.shells, f.triangles, MPI_COMM_WORLD);
  for (const std::array<int, 3>& legs : {std::array<int, 3>{0, 0, 1}, std::array<int, 3>{0, 1, 2}}) {
    SCOPED_TRACE("legs " + std::to_string(legs[0]) + std::to_string(legs[1]) + std::to_string(legs[2]));
    const std::array<const SlabField<double>*, 3> fields = {&f.delta[static_cast<std::size_t>(legs[0])],
                                                            &f.delta[static_cast<std::size_t>(legs[1])],
                                                            &f.delta[static_cast<std::size_t>(legs[2])]};
    const auto sums = bispectrum_mode_sums(multipole_products(fields, axis, multipoles), f.layout, f.binning,
                                           f.shells, f.triangles, Precision::Double, MPI_COMM_WORLD);
    const auto plain = bispectrum_mode_sums({{f.leg(legs[0]), f.leg(legs[1]), f.leg(legs[2])}}, f.layout, f.binning,
                                            f.shells, f.triangles, Precision::Double, MPI_COMM_WORLD);
    BispectrumTable table = assemble_bispectrum(f.triangles, f.binning, geometry, plain[0], inputs, legs);
    add_bispectrum_multipoles(table, f.triangles, f.binning, geometry, ells, multipoles, sums, inputs, legs);
    EXPECT_GT(expect_multipoles_match(f, geometry, table, multipoles, legs, axis), 30);
  }
}

}  // namespace
}  // namespace bispec
