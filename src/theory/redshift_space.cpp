#include "bispec/theory/redshift_space.hpp"

#include <cmath>
#include <string>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {

// Trapezoid nodes in φ: exact for trigonometric polynomials of degree < kAzimuths, and B_s L_ℓ has
// degree 8 + ℓ in cos φ, sin φ; one panel of 8-point Gauss–Legendre in μ1 is exact to degree 15.
constexpr int kAzimuths = 16;
static_assert(8 + kMultipoleOrders.back() < kAzimuths && 8 + kMultipoleOrders.back() <= 15,
              "the orientation quadrature is exact only up to L_7: add azimuths and panels for a higher order");

// G2 = 3/7 + (μ/2)(k1/k2 + k2/k1) + (4/7) μ² (e.g. Bernardeau et al. 2002 eq. 45).
double kernel_g2(double k1, double k2, double mu) {
  return 3.0 / 7.0 + 0.5 * mu * (k1 / k2 + k2 / k1) + 4.0 / 7.0 * mu * mu;
}

// cos of the angle between legs a and b of a closed triangle with third side c.
double cos_between(double a, double b, double c) {
  const double cosine = (c * c - a * a - b * b) / (2 * a * b);
  return std::fmax(-1.0, std::fmin(1.0, cosine));
}

}  // namespace

double kaiser_multipole(int ell, double P_lin, double f) {
  switch (ell) {
    case 0:
      return (1 + 2 * f / 3 + f * f / 5) * P_lin;
    case 2:
      return (4 * f / 3 + 4 * f * f / 7) * P_lin;
    case 4:
      return 8 * f * f / 35 * P_lin;
    default:
      return 0.0;
  }
}

RedshiftSpaceTreeModel::RedshiftSpaceTreeModel(const TreeLevelModel& real_space, const LinearPower& power,
                                               double z)
    : real_space_(real_space), power_(power), z_(z), f_(power.background().growth_rate(z)) {}

double RedshiftSpaceTreeModel::at(const TriangleSides& t, const LegCosines& mu) const {
  const double k[3] = {t.k1, t.k2, t.k3};
  const double m[3] = {mu.mu1, mu.mu2, mu.mu3};
  double P[3], Z1[3];
  for (int i = 0; i < 3; ++i) {
    P[i] = power_.linear(k[i], z_);
    Z1[i] = 1 + f_ * m[i] * m[i];
  }
  double B = Z1[0] * Z1[1] * Z1[2] * real_space_.primordial(t);
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    // k_a + k_b = −k_c: its length is k_c and its line-of-sight component k_a μ_a + k_b μ_b.
    const double los = k[a] * m[a] + k[b] * m[b];
    const double mu_ab = los / k[c];
    const double cab = cos_between(k[a], k[b], k[c]);
    const double Z2 = kernel_f2(k[a], k[b], cab) + f_ * mu_ab * mu_ab * kernel_g2(k[a], k[b], cab) +
                      0.5 * f_ * los * (m[a] / k[a] * Z1[b] + m[b] / k[b] * Z1[a]);
    B += 2 * Z2 * Z1[a] * Z1[b] * P[a] * P[b];
  }
  return B;
}

RedshiftSpaceBispectrum RedshiftSpaceTreeModel::multipoles(const TriangleSides& t) const {
  RedshiftSpaceBispectrum result;
  for_each_orientation(t, 1, kAzimuths, [&](const LegCosines& mu, double weight) {
    const double B = at(t, mu);
    const double legs[3] = {mu.mu1, mu.mu2, mu.mu3};
    for (std::size_t o = 0; o < kMultipoleOrders.size(); ++o) {
      const int ell = kMultipoleOrders[o];
      for (int j = 0; j < 3; ++j) result.B[o][j] += (2 * ell + 1) * weight * B * legendre(ell, legs[j]);
    }
  });
  return result;
}

}  // namespace bispec
