// The Gaussian variances of the multipoles (docs/conventions.md: Redshift space) against closed forms
// and an independent average over directions: for isotropic power the addition theorem gives
// ⟨L_ℓ(μ_a) L_ℓ(μ_b)⟩ = L_ℓ(k̂_a·k̂_b)/(2ℓ+1); Kaiser's P(1 + fμ²)² has ⟨P_tot²⟩ in closed form; and for
// Kaiser's power on every leg, B{ℓ}_{j}_var_gauss equals a direct average over a grid of line-of-sight
// directions about a triangle written out as vectors.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "bispec/estimate/multipole_variance.hpp"
#include "bispec/estimate/multipoles.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kVolume = 1.0e6, kShot = 40.0;

double l2(double mu) { return 0.5 * (3 * mu * mu - 1); }
double l4(double mu) { return (35 * mu * mu * mu * mu - 30 * mu * mu + 3) / 8; }

// Three shells with power P, and with Kaiser's multipoles of (1 + fμ²)² P when f > 0.
PowerSpectrumTable shells(double f) {
  PowerSpectrumTable t;
  for (int b = 0; b < 3; ++b) {
    const double p = 1000.0 * (b + 1);
    t.k_center.push_back(0.01 * (b + 1));
    t.n_modes.push_back(100 * (b + 1));
    t.P.push_back((1 + 2 * f / 3 + f * f / 5) * p);
    t.P2.push_back((4 * f / 3 + 4 * f * f / 7) * p);
    t.P4.push_back(8 * f * f / 35 * p);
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
  power.P2.clear();
  power.P4.clear();
  add_power_multipole_variances(power, {0, 2, 4}, kShot);
  for (std::size_t b = 0; b < 3; ++b) {
    const double total = power.P[b] + kShot, plain = 2 * total * total / static_cast<double>(power.n_modes[b]);
    EXPECT_NEAR(power.P0_var_gauss[b], plain, 1e-12 * plain);  // (2ℓ+1)² ⟨L_ℓ²⟩ = 2ℓ + 1
    EXPECT_NEAR(power.P2_var_gauss[b], 5 * plain, 1e-12 * plain);
    EXPECT_NEAR(power.P4_var_gauss[b], 9 * plain, 1e-12 * plain);
  }
  BispectrumTable t = rows();
  add_bispectrum_multipole_variances(t, {0, 2, 4}, power, kShot, kVolume);
  for (std::size_t r = 0; r < t.size(); ++r) {
    const std::array<int, 3> bins = {t.i1[r], t.i2[r], t.i3[r]};
    const std::array<double, 3> k = {t.k1_eff[r], t.k2_eff[r], t.k3_eff[r]};
    double product = 1;
    for (int b : bins) product *= power.P[static_cast<std::size_t>(b)] + kShot;
    const double base = kVolume * product / static_cast<double>(t.ntri[r]);
    // s_B: 1, 2 or 6 permutations keep the legs in their shells.
    const int s_b = bins[0] == bins[2] ? 6 : (bins[0] == bins[1] || bins[1] == bins[2]) ? 2 : 1;
    EXPECT_NEAR(t.B0_1_var_gauss[r], s_b * base, 1e-9 * s_b * base) << "row " << r;
    for (int j = 0; j < 3; ++j) {
      // Σ_σ (2ℓ+1)² L_ℓ(k̂_j·k̂_σ(j))/(2ℓ+1): σ(j) = j for the identity, the other leg of j's shell
      // for the swap, and (equilateral) each leg twice.
      for (int ell : {2, 4}) {
        double sum = 0;
        std::array<int, 3> sigma = {0, 1, 2};
        do {
          if (bins[0] != bins[static_cast<std::size_t>(sigma[0])] || bins[1] != bins[static_cast<std::size_t>(sigma[1])] ||
              bins[2] != bins[static_cast<std::size_t>(sigma[2])])
            continue;
          const int a = sigma[static_cast<std::size_t>(j)];
          double c = 1;
          if (a != j) c = cos_between(k[static_cast<std::size_t>(j)], k[static_cast<std::size_t>(a)], k[static_cast<std::size_t>(3 - a - j)]);
          sum += ell == 2 ? l2(c) : l4(c);
        } while (std::next_permutation(sigma.begin(), sigma.end()));
        const double want = (2 * ell + 1) * sum * base;
        const double got = (t.*bispectrum_multipole_variance_column(ell, j))[r];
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
    EXPECT_NEAR(power.P0_var_gauss[b], want, 1e-10 * want);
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

TEST(MultipoleVariance, KaiserBispectrumVarianceIsTheDirectionAverage) {
  const double f = 0.6;
  const PowerSpectrumTable power = shells(f);
  BispectrumTable t = rows();
  add_bispectrum_multipole_variances(t, {0, 2, 4}, power, 0.0, kVolume);
  // The general row (one pairing): (2ℓ+1)² V/N_tri ⟨L_ℓ(μ_j)² Π_a P_a (1 + fμ_a²)²⟩.
  const std::array<double, 3> k = {t.k1_eff[0], t.k2_eff[0], t.k3_eff[0]};
  for (int ell : {0, 2, 4})
    for (int j = 0; j < (ell == 0 ? 1 : 3); ++j) {
      const double average = direction_average(k, [&](const std::array<double, 3>& mu) {
        double product = 1;
        for (int a = 0; a < 3; ++a) {
          const double z = 1 + f * mu[static_cast<std::size_t>(a)] * mu[static_cast<std::size_t>(a)];
          product *= 1000.0 * (a + 1) * z * z;
        }
        const double m = mu[static_cast<std::size_t>(j)];
        const double w = ell == 0 ? 1 : ell == 2 ? l2(m) : l4(m);
        return w * w * product;
      });
      const double want = (2 * ell + 1) * (2 * ell + 1) * kVolume / 500.0 * average;
      EXPECT_NEAR((t.*bispectrum_multipole_variance_column(ell, j))[0], want, 2e-5 * want)
          << "ell " << ell << " leg " << j;
    }
}

}  // namespace
}  // namespace bispec
