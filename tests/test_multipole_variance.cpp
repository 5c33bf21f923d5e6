// The Gaussian variances of the multipoles (docs/conventions.md: Redshift space) against closed forms
// and an independent average over directions: for isotropic power the addition theorem gives
// ⟨L_ℓ(μ_a) L_ℓ(μ_b)⟩ = L_ℓ(k̂_a·k̂_b)/(2ℓ+1); Kaiser's P(1 + fμ²)² has ⟨P_tot²⟩ in closed form; and for
// Kaiser's power on every leg, B{ℓ}_{j}_var_gauss equals a direct average over a grid of line-of-sight
// directions about a triangle written out as vectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "bispec/estimate/multipole_variance.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/multipoles.hpp"
#include "bispec/shells/binning.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kVolume = 1.0e6, kShot = 40.0;

double l2(double mu) { return 0.5 * (3 * mu * mu - 1); }
double l4(double mu) { return (35 * mu * mu * mu * mu - 30 * mu * mu + 3) / 8; }
double l6(double mu) {
  const double m2 = mu * mu;
  return (231 * m2 * m2 * m2 - 315 * m2 * m2 + 105 * m2 - 5) / 16;
}
// L_ℓ for ℓ = 0, 2, 4, 6 from the closed forms above.
double l_of(int ell, double mu) { return ell == 0 ? 1 : ell == 2 ? l2(mu) : ell == 4 ? l4(mu) : l6(mu); }

// The share of L_6 in the test's anisotropic power: P_6 = kG6 P beside Kaiser's multipoles.
constexpr double kG6 = 0.05;

// Three shells with power P, and with Kaiser's multipoles of (1 + fμ²)² P when f > 0, and
// P6 = kG6 P too when `with_p6`.
PowerSpectrumTable shells(double f, bool with_p6 = false) {
  PowerSpectrumTable t;
  for (int b = 0; b < 3; ++b) {
    const double p = 1000.0 * (b + 1);
    t.k_center.push_back(0.01 * (b + 1));
    t.n_modes.push_back(100 * (b + 1));
    t.P.push_back((1 + 2 * f / 3 + f * f / 5) * p);
    t.multipoles["P2"].push_back((4 * f / 3 + 4 * f * f / 7) * p);
    t.multipoles["P4"].push_back(8 * f * f / 35 * p);
    if (with_p6) t.multipoles["P6"].push_back(kG6 * p);
  }
  return t;
}

// One triangle row of shells (i1, i2, i3) with effective sides k (h/Mpc).
void add_row(BispectrumTable& t, std::array<int, 3> bins, std::array<double, 3> k, std::int64_t ntri) {
  t.i1.push_back(bins[0]);
  t.i2.push_back(bins[1]);
  t.i3.push_back(bins[2]);
  t.k1_eff.push_back(k[0]);
  t.k2_eff.push_back(k[1]);
  t.k3_eff.push_back(k[2]);
  t.ntri.push_back(ntri);
  t.B.push_back(0);
}

// A general, an isosceles and an equilateral row (1, 2 and 6 pairings).
BispectrumTable rows() {
  BispectrumTable t;
  add_row(t, {0, 1, 2}, {0.010, 0.020, 0.027}, 500);
  add_row(t, {1, 1, 2}, {0.020, 0.021, 0.030}, 800);
  add_row(t, {2, 2, 2}, {0.030, 0.030, 0.030}, 1200);
  return t;
}

double cos_between(double a, double b, double c) { return (c * c - a * a - b * b) / (2 * a * b); }

TEST(MultipoleVariance, IsotropicPowerGivesTheRealSpaceVarianceTimesTheAdditionTheorem) {
  PowerSpectrumTable power = shells(0.0);
  power.multipoles.at("P2").clear();
  power.multipoles.at("P4").clear();
  add_power_multipole_variances(power, {0, 2, 4, 6}, kShot);
  for (std::size_t b = 0; b < 3; ++b) {
    const double total = power.P[b] + kShot, plain = 2 * total * total / static_cast<double>(power.n_modes[b]);
    EXPECT_NEAR(power.multipoles.at("P0_var_gauss")[b], plain, 1e-12 * plain);  // (2ℓ+1)² ⟨L_ℓ²⟩ = 2ℓ + 1
    EXPECT_NEAR(power.multipoles.at("P2_var_gauss")[b], 5 * plain, 1e-12 * plain);
    EXPECT_NEAR(power.multipoles.at("P4_var_gauss")[b], 9 * plain, 1e-12 * plain);
    EXPECT_NEAR(power.multipoles.at("P6_var_gauss")[b], 13 * plain, 1e-12 * plain);
  }
  BispectrumTable t = rows();
  add_bispectrum_multipole_variances(t, {0, 2, 4, 6}, power, kShot, kVolume);
  for (std::size_t r = 0; r < t.size(); ++r) {
    const std::array<int, 3> bins = {t.i1[r], t.i2[r], t.i3[r]};
    const std::array<double, 3> k = {t.k1_eff[r], t.k2_eff[r], t.k3_eff[r]};
    double product = 1;
    for (int b : bins) product *= power.P[static_cast<std::size_t>(b)] + kShot;
    const double base = kVolume * product / static_cast<double>(t.ntri[r]);
    // s_B: 1, 2 or 6 permutations keep the legs in their shells.
    const int s_b = bins[0] == bins[2] ? 6 : (bins[0] == bins[1] || bins[1] == bins[2]) ? 2 : 1;
    EXPECT_NEAR(t.multipoles.at("B0_1_var_gauss")[r], s_b * base, 1e-9 * s_b * base) << "row " << r;
    for (int j = 0; j < 3; ++j) {
      // Σ_σ (2ℓ+1)² L_ℓ(k̂_j·k̂_σ(j))/(2ℓ+1): σ(j) = j for the identity, the other leg of j's shell
      // for the swap, and (equilateral) each leg twice.
      for (int ell : {2, 4, 6}) {
        double sum = 0;
        std::array<int, 3> sigma = {0, 1, 2};
        do {
          if (bins[0] != bins[static_cast<std::size_t>(sigma[0])] || bins[1] != bins[static_cast<std::size_t>(sigma[1])] ||
              bins[2] != bins[static_cast<std::size_t>(sigma[2])])
            continue;
          const int a = sigma[static_cast<std::size_t>(j)];
          double c = 1;
          if (a != j) c = cos_between(k[static_cast<std::size_t>(j)], k[static_cast<std::size_t>(a)], k[static_cast<std::size_t>(3 - a - j)]);
          sum += l_of(ell, c);
        } while (std::next_permutation(sigma.begin(), sigma.end()));
        const double want = (2 * ell + 1) * sum * base;
        const double got = bispectrum_multipole(t, ell, j, MultipolePart::var_gauss)[r];
        EXPECT_NEAR(got, want, 1e-9 * (2 * ell + 1) * s_b * base) << "row " << r << " ell " << ell << " leg " << j;
      }
    }
  }
}

TEST(MultipoleVariance, KaiserPowerVarianceIsTheClosedForm) {
  const double f = 0.8;
  PowerSpectrumTable power = shells(f);
  add_power_multipole_variances(power, {0}, 0.0);
  for (std::size_t b = 0; b < 3; ++b) {
    const double p = 1000.0 * static_cast<double>(b + 1);
    // ⟨(1 + fμ²)⁴⟩ = 1 + 4f/3 + 6f²/5 + 4f³/7 + f⁴/9.
    const double moment = 1 + 4 * f / 3 + 6 * f * f / 5 + 4 * f * f * f / 7 + f * f * f * f / 9;
    const double want = 2 * p * p * moment / static_cast<double>(power.n_modes[b]);
    EXPECT_NEAR(power.multipoles.at("P0_var_gauss")[b], want, 1e-10 * want);
  }
}

// ⟨g⟩ over line-of-sight directions n̂ by a midpoint grid in (cos θ, φ), with the triangle's legs
// written as vectors in a fixed frame.
template <class G>
double direction_average(const std::array<double, 3>& k, const G& g) {
  const double c12 = cos_between(k[0], k[1], k[2]), s12 = std::sqrt(1 - c12 * c12);
  const std::array<std::array<double, 3>, 3> q = {{{0, 0, k[0]},
                                                   {k[1] * s12, 0, k[1] * c12},
                                                   {-k[1] * s12, 0, -k[0] - k[1] * c12}}};
  const int nt = 4000, np = 64;  // midpoint error ~ 1e-6 relative for degree 20
  double sum = 0;
  for (int it = 0; it < nt; ++it) {
    const double ct = -1 + 2 * (it + 0.5) / nt, st = std::sqrt(1 - ct * ct);
    for (int ip = 0; ip < np; ++ip) {
      const double phi = 2 * kPi * (ip + 0.5) / np;
      const std::array<double, 3> n = {st * std::cos(phi), st * std::sin(phi), ct};
      std::array<double, 3> mu{};
      for (int a = 0; a < 3; ++a) {
        const auto& v = q[static_cast<std::size_t>(a)];
        mu[static_cast<std::size_t>(a)] = (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]) / k[static_cast<std::size_t>(a)];
      }
      sum += g(mu);
    }
  }
  return sum / (nt * np);
}

// With ℓ = 6 measured, P_tot has a P_6 term too: Kaiser's power plus kG6 P L_6.
TEST(MultipoleVariance, KaiserBispectrumVarianceIsTheDirectionAverage) {
  const double f = 0.6;
  const PowerSpectrumTable power = shells(f, true);
  BispectrumTable t = rows();
  add_bispectrum_multipole_variances(t, {0, 2, 4, 6}, power, 0.0, kVolume);
  // The general row (one pairing): (2ℓ+1)² V/N_tri ⟨L_ℓ(μ_j)² Π_a P_a [(1 + fμ_a²)² + kG6 L_6(μ_a)]⟩.
  const std::array<double, 3> k = {t.k1_eff[0], t.k2_eff[0], t.k3_eff[0]};
  for (int ell : {0, 2, 4, 6})
    for (int j = 0; j < (ell == 0 ? 1 : 3); ++j) {
      const double average = direction_average(k, [&](const std::array<double, 3>& mu) {
        double product = 1;
        for (int a = 0; a < 3; ++a) {
          const double m = mu[static_cast<std::size_t>(a)], z = 1 + f * m * m;
          product *= 1000.0 * (a + 1) * (z * z + kG6 * l6(m));
        }
        const double w = l_of(ell, mu[static_cast<std::size_t>(j)]);
        return w * w * product;
      });
      const double want = (2 * ell + 1) * (2 * ell + 1) * kVolume / 500.0 * average;
      EXPECT_NEAR(bispectrum_multipole(t, ell, j, MultipolePart::var_gauss)[0], want, 2e-5 * want)
          << "ell " << ell << " leg " << j;
    }
}

// Two tracers A and B of one field with amplitudes c_XY = 1, 3, 2 (AA, BB, AB) of Kaiser's power:
// P_XY(k, μ) = c_XY P (1 + fμ²)², A Poisson with P_shot, B without (distinct tracers: P_AB and P_BB
// have none).
InputSpectra two_tracers(double f, bool with_p6 = false) {
  InputSpectra in;
  in.power.assign(2, std::vector<PowerSpectrumTable>(2));
  const std::array<std::array<double, 2>, 2> c = {{{1.0, 2.0}, {2.0, 3.0}}};
  for (std::size_t x = 0; x < 2; ++x)
    for (std::size_t y = 0; y < 2; ++y) {
      PowerSpectrumTable p = shells(f, with_p6);
      for (auto& column : p.multipoles)
        for (double& v : column.second) v *= c[x][y];
      for (double& v : p.P) v *= c[x][y];
      in.power[x][y] = p;
    }
  ShotNoise a;
  a.poisson = true;
  a.p_shot = kShot;
  a.b_shot_constant = kShot * kShot;
  in.shot = {a, ShotNoise{}};
  in.tracer = {0, 1};
  return in;
}

// Cross multipoles (docs/conventions.md: Redshift space): P{ℓ}_var_gauss of A×B is
// (2ℓ+1)²⟨L_ℓ² (P_tot,AA P_tot,BB + P_tot,AB²)⟩/M, and B{ℓ}_{j}_var_gauss of AAB and ABB sums over
// the pairings that keep each leg in its shell the products of P_tot of the inputs each pairing
// joins, against a direct average over directions; rows (0, 1, 1) and (1, 1, 2) join legs of
// different inputs and of one.
TEST(MultipoleVariance, CrossVariancesPairTheInputsOfTheLegs) {
  const double f = 0.5;
  InputSpectra in = two_tracers(f, true);
  add_power_multipole_variances(in.power[0][1], in.power[0][0], in.power[1][1], {0, 2, 4, 6},
                                {kShot, 0.0, in.pair_shot(0, 1)});
  const std::array<std::array<double, 2>, 2> c = {{{1.0, 2.0}, {2.0, 3.0}}};
  const auto p_tot = [&](std::size_t x, std::size_t y, std::size_t b, double mu) {
    const double z = 1 + f * mu * mu;
    return c[x][y] * 1000.0 * static_cast<double>(b + 1) * (z * z + kG6 * l6(mu)) + (x == 0 && y == 0 ? kShot : 0.0);
  };
  for (std::size_t b = 0; b < 3; ++b)
    for (int ell : {0, 2, 4, 6}) {
      // ⟨g(μ)⟩ over μ ∈ [−1, 1] by the midpoint rule.
      double average = 0;
      const int n = 20000;
      for (int i = 0; i < n; ++i) {
        const double mu = -1 + 2 * (i + 0.5) / n, l = l_of(ell, mu);
        average += l * l * (p_tot(0, 0, b, mu) * p_tot(1, 1, b, mu) + p_tot(0, 1, b, mu) * p_tot(0, 1, b, mu)) / n;
      }
      const double want = (2 * ell + 1) * (2 * ell + 1) * average / static_cast<double>(in.power[0][1].n_modes[b]);
      EXPECT_NEAR(power_multipole(in.power[0][1], ell, MultipolePart::var_gauss)[b], want, 1e-6 * want)
          << "bin " << b << " ell " << ell;
    }

  for (const std::array<int, 3>& legs : {std::array<int, 3>{0, 0, 1}, std::array<int, 3>{0, 1, 1}}) {
    BispectrumTable t;
    add_row(t, {0, 1, 1}, {0.010, 0.020, 0.022}, 500);
    add_row(t, {1, 1, 2}, {0.020, 0.021, 0.030}, 800);
    add_bispectrum_multipole_variances(t, {0, 2, 4, 6}, in, legs, kVolume);
    for (std::size_t r = 0; r < t.size(); ++r) {
      const std::array<int, 3> bins = {t.i1[r], t.i2[r], t.i3[r]};
      const std::array<double, 3> k = {t.k1_eff[r], t.k2_eff[r], t.k3_eff[r]};
      for (int ell : {0, 2, 4, 6})
        for (int j = 0; j < (ell == 0 ? 1 : 3); ++j) {
          const double average = direction_average(k, [&](const std::array<double, 3>& mu) {
            double sum = 0;
            std::array<int, 3> sigma = {0, 1, 2};
            do {
              bool kept = true;
              for (std::size_t a = 0; a < 3; ++a) kept = kept && bins[a] == bins[static_cast<std::size_t>(sigma[a])];
              if (!kept) continue;
              double product = 1;
              for (std::size_t a = 0; a < 3; ++a)
                product *= p_tot(static_cast<std::size_t>(legs[a]),
                                 static_cast<std::size_t>(legs[static_cast<std::size_t>(sigma[a])]),
                                 static_cast<std::size_t>(bins[a]), mu[a]);
              sum += l_of(ell, mu[static_cast<std::size_t>(j)]) *
                     l_of(ell, mu[static_cast<std::size_t>(sigma[static_cast<std::size_t>(j)])]) * product;
            } while (std::next_permutation(sigma.begin(), sigma.end()));
            return sum;
          });
          const double want =
              (2 * ell + 1) * (2 * ell + 1) * kVolume / static_cast<double>(t.ntri[r]) * average;
          const double scale = (2 * ell + 1) * (2 * ell + 1) * kVolume / static_cast<double>(t.ntri[r]) *
                               direction_average(k, [&](const std::array<double, 3>& mu) {
                                 double product = 1;
                                 for (std::size_t a = 0; a < 3; ++a)
                                   product *= p_tot(static_cast<std::size_t>(legs[a]), static_cast<std::size_t>(legs[a]),
                                                    static_cast<std::size_t>(bins[a]), mu[a]);
                                 return product;
                               });
          EXPECT_NEAR(bispectrum_multipole(t, ell, j, MultipolePart::var_gauss)[r], want, 2e-5 * scale)
              << "legs " << legs[0] << legs[1] << legs[2] << " row " << r << " ell " << ell << " leg " << j;
        }
    }
  }
}

// The shot noise of a cross combination's multipoles (docs/conventions.md: Redshift space): of AAB
// with A Poisson and B another tracer only the two A legs share objects, so
// B_ℓ^(j)_shot = P_shot P_ℓ,AB(k3) L_ℓ(cos θ_j3); ABB and ABA have none from B, and ABA's A legs
// give P_shot P_ℓ,AB(k2) L_ℓ(cos θ_j2).
TEST(MultipoleVariance, CrossShotNoiseHasATermForTheLegsOnOneTracer) {
  InputSpectra in = two_tracers(0.5, true);
  const Binning binning = make_binning(24, 500.0, 2.0, 0.0, 0.0, false);
  const std::vector<Triangle> triangles = {{0, 1, 2, true}, {1, 1, 2, true}};
  TriangleGeometry geometry;
  geometry.ntri = {400, 900};
  geometry.k1_eff = {2.1, 4.0};
  geometry.k2_eff = {3.9, 4.1};
  geometry.k3_eff = {5.2, 5.9};
  geometry.cos12_eff = {0, 0};
  const std::vector<int> ells = {0, 2, 4, 6};
  const std::vector<MultipoleLeg> multipoles = bispectrum_multipoles(ells);
  const std::vector<std::vector<double>> zero(multipoles.size(), std::vector<double>(2, 0.0));
  for (const std::array<int, 3>& legs :
       {std::array<int, 3>{0, 0, 1}, std::array<int, 3>{0, 1, 0}, std::array<int, 3>{0, 1, 1}}) {
    BispectrumTable t = assemble_bispectrum(triangles, binning, geometry, std::vector<double>(2, 0.0), in, legs);
    add_bispectrum_multipoles(t, triangles, binning, geometry, ells, multipoles, zero, in, legs);
    EXPECT_EQ(t.multipoles.at("B0_1_shot"), t.B_shot);
    // The leg c opposite the two A legs, if there are two.
    const int c = legs == std::array<int, 3>{0, 0, 1} ? 2 : legs == std::array<int, 3>{0, 1, 0} ? 1 : -1;
    for (std::size_t r = 0; r < t.size(); ++r) {
      const std::array<int, 3> bins = {triangles[r].i, triangles[r].j, triangles[r].l};
      const std::array<double, 3> k = {geometry.k1_eff[r], geometry.k2_eff[r], geometry.k3_eff[r]};
      for (const MultipoleLeg& m : multipoles) {
        double want = 0;
        if (c >= 0) {
          const std::size_t cc = static_cast<std::size_t>(c), jj = static_cast<std::size_t>(m.leg);
          const double cosine = c == m.leg ? 1.0 : cos_between(k[jj], k[cc], k[3 - cc - jj]);
          const double p_ell = power_multipole(in.power[0][1], m.ell)[static_cast<std::size_t>(bins[cc])];
          want = kShot * p_ell * l_of(m.ell, cosine);
        }
        const double got = bispectrum_multipole(t, m.ell, m.leg, MultipolePart::shot)[r];
        EXPECT_NEAR(got, want, 1e-12 * (std::abs(want) + 1)) << "row " << r << " ell " << m.ell << " leg " << m.leg;
        EXPECT_EQ(bispectrum_multipole(t, m.ell, m.leg)[r], -got);
      }
    }
  }
}

}  // namespace
}  // namespace bispec
