#include "bispec/estimate/multipole_variance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

#include "bispec/core/error.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/multipoles.hpp"
#include "bispec/math/legendre.hpp"
#include "bispec/math/orientation.hpp"

namespace bispec {

namespace {

int highest_order(const std::vector<int>& ells) {
  return ells.empty() ? 0 : *std::max_element(ells.begin(), ells.end());
}

// The shells' averages over μ: L_ℓ² P_tot² has degree ≤ 4ℓ_max in μ, which two panels of
// Gauss–Legendre give to ~1e-7 up to ℓ_max = 4 (degree 16) and eight to ~1e-11 at ℓ_max = 6.
std::size_t cosine_panels(const std::vector<int>& ells) {
  const int degree = 4 * highest_order(ells);
  return degree <= 16 ? 2 : static_cast<std::size_t>(degree / 3);
}

// The triangles' averages: Gauss–Legendre panels in μ1 and trapezoid nodes in φ. The integrand
// L_ℓ L_ℓ Π_a P_tot has degree ≤ 2ℓ + 3ℓ_max = 5ℓ_max in n̂: for ℓ_max ≤ 4, 2 panels and 24 azimuths
// (to ~1e-5 at degree 20); for ℓ_max = 6, 6 panels and 32 azimuths (to ~1e-9 at degree 30).
struct OrientationRule {
  std::size_t panels = 2;
  int azimuths = 24;
};

OrientationRule orientation_rule(const std::vector<int>& ells) {
  const int degree = 5 * highest_order(ells);
  OrientationRule rule;
  if (degree > 20) rule.panels = static_cast<std::size_t>(degree / 5);
  rule.azimuths = std::max(rule.azimuths, degree + 2);
  return rule;
}

// P_tot(k_b, μ) of docs/conventions.md: Redshift space for one shell b of one pair of inputs:
// p[i] the P_ℓ of kMultipoleOrders[i] (0 where not measured), p[0] = P + P_shot.
using OrderValues = std::array<double, kMultipoleOrders.size()>;

// L_ℓ(μ) of every order of kMultipoleOrders, from one recursion (legendre_up_to: the bits of legendre).
OrderValues legendre_of_orders(double mu) {
  double all[kMultipoleOrders.back() + 1];
  legendre_up_to(kMultipoleOrders.back(), mu, all);
  OrderValues out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = all[kMultipoleOrders[i]];
  return out;
}

struct ShellPower {
  OrderValues p{};
  double at(double mu) const { return at(legendre_of_orders(mu)); }
  // The same from L_ℓ(μ) of every order (legendre_of_orders), as one μ's cosines serve several.
  double at(const OrderValues& l) const {
    double sum = p[0];
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p[i] != 0) sum += p[i] * l[i];
    return sum;
  }
};

// Where `ell` sits in kMultipoleOrders.
std::size_t order_index(int ell) {
  const auto found = std::find(kMultipoleOrders.begin(), kMultipoleOrders.end(), ell);
  if (found == kMultipoleOrders.end())
    throw Error("multipoles", "no Gaussian variance for ell = " + std::to_string(ell) + " (of 0, 2, 4, 6)");
  return static_cast<std::size_t>(found - kMultipoleOrders.begin());
}

ShellPower shell_power(const PowerSpectrumTable& power, std::size_t b, double p_shot) {
  ShellPower s;
  s.p[0] = power.P[b] + p_shot;
  for (std::size_t i = 1; i < s.p.size(); ++i) {
    const std::vector<double>& p_ell = power_multipole(power, kMultipoleOrders[i]);
    if (!p_ell.empty()) s.p[i] = p_ell[b];
  }
  return s;
}

}  // namespace

void add_power_multipole_variances(PowerSpectrumTable& xy, const PowerSpectrumTable& xx,
                                   const PowerSpectrumTable& yy, const std::vector<int>& ells,
                                   const std::array<double, 3>& p_shot) {
  const std::size_t panels = cosine_panels(ells);
  for (const int ell : ells) {
    std::vector<double> column(xy.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t b = 0; b < xy.size(); ++b) {
      if (xy.n_modes[b] <= 0) continue;  // an empty shell
      const ShellPower pxx = shell_power(xx, b, p_shot[0]), pyy = shell_power(yy, b, p_shot[1]),
                       pxy = shell_power(xy, b, p_shot[2]);
      const double average = average_over_cosine([&](double mu) {
        const double l2 = legendre(ell, mu) * legendre(ell, mu);
        return l2 * (pxx.at(mu) * pyy.at(mu) + pxy.at(mu) * pxy.at(mu));
      }, panels);
      column[b] = (2.0 * ell + 1) * (2.0 * ell + 1) * average / static_cast<double>(xy.n_modes[b]);
    }
    power_multipole(xy, ell, MultipolePart::var_gauss) = std::move(column);
  }
}

void add_power_multipole_variances(PowerSpectrumTable& table, const std::vector<int>& ells, double p_shot) {
  add_power_multipole_variances(table, table, table, ells, {p_shot, p_shot, p_shot});
}

void add_bispectrum_multipole_variances(BispectrumTable& table, const std::vector<int>& ells,
                                        const InputSpectra& inputs, const std::array<int, 3>& legs,
                                        double volume) {
  std::vector<MultipoleLeg> measured = bispectrum_multipoles(ells);
  if (std::find(ells.begin(), ells.end(), 0) != ells.end()) measured.insert(measured.begin(), {0, 0});
  for (const MultipoleLeg& m : measured) bispectrum_multipole(table, m.ell, m.leg, MultipolePart::var_gauss).clear();
  const OrientationRule rule = orientation_rule(ells);
  for (std::size_t r = 0; r < table.size(); ++r) {
    const std::array<int, 3> bins = {table.i1[r], table.i2[r], table.i3[r]};
    // P_tot of the inputs of legs a and s at the shell of leg a (the same shell as leg s's for the
    // pairings below).
    std::array<std::array<ShellPower, 3>, 3> p;
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t s = 0; s < 3; ++s)
        p[a][s] = shell_power(inputs.power[static_cast<std::size_t>(legs[a])][static_cast<std::size_t>(legs[s])],
                              static_cast<std::size_t>(bins[a]), inputs.pair_shot(legs[a], legs[s]));
    const std::vector<std::array<int, 3>> pairings = pairings_within_shells(bins);
    const TriangleSides sides{table.k1_eff[r], table.k2_eff[r], table.k3_eff[r]};
    std::vector<double> sums(measured.size(), 0.0);
    std::vector<std::array<double, 3>> l(measured.size());  // L_ℓ(μ_a) of each multipole
    std::vector<std::size_t> order(measured.size());  // of each multipole in kMultipoleOrders
    for (std::size_t i = 0; i < measured.size(); ++i) order[i] = order_index(measured[i].ell);
    for_each_orientation(sides, rule.panels, rule.azimuths, [&](const LegCosines& cosines, double w) {
      // L_ℓ(μ_a) of every order once per leg, for P_tot and the multipoles' weights alike.
      const std::array<OrderValues, 3> legendre_at = {legendre_of_orders(cosines.mu1),
                                                      legendre_of_orders(cosines.mu2),
                                                      legendre_of_orders(cosines.mu3)};
      std::array<std::array<double, 3>, 3> at{};  // P_tot of legs a and s at (k_a, μ_a), s in a's shell
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t s = 0; s < 3; ++s)
          if (bins[a] == bins[s]) at[a][s] = p[a][s].at(legendre_at[a]);
      for (std::size_t i = 0; i < measured.size(); ++i)
        for (std::size_t a = 0; a < 3; ++a) l[i][a] = legendre_at[a][order[i]];
      for (const std::array<int, 3>& s : pairings) {
        // Π_a P_tot of the inputs of legs a and σ(a) (docs/conventions.md: Redshift space).
        const std::array<std::size_t, 3> sigma = {static_cast<std::size_t>(s[0]), static_cast<std::size_t>(s[1]),
                                                  static_cast<std::size_t>(s[2])};
        const double product = at[0][sigma[0]] * at[1][sigma[1]] * at[2][sigma[2]];
        for (std::size_t i = 0; i < measured.size(); ++i) {
          const std::size_t j = static_cast<std::size_t>(measured[i].leg);
          sums[i] += w * l[i][j] * l[i][sigma[j]] * product;
        }
      }
    });
    for (std::size_t i = 0; i < measured.size(); ++i) {
      const double norm = (2.0 * measured[i].ell + 1) * (2.0 * measured[i].ell + 1) * volume /
                          static_cast<double>(table.ntri[r]);
      bispectrum_multipole(table, measured[i].ell, measured[i].leg, MultipolePart::var_gauss).push_back(norm * sums[i]);
    }
  }
}

void add_bispectrum_multipole_variances(BispectrumTable& table, const std::vector<int>& ells,
                                        const PowerSpectrumTable& power, double p_shot, double volume) {
  ShotNoise shot;
  shot.poisson = p_shot > 0;
  shot.p_shot = p_shot;
  add_bispectrum_multipole_variances(table, ells, one_input(power, shot), {0, 0, 0}, volume);
}

}  // namespace bispec
