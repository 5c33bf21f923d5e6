#include "bispec/theory/tree_level.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {

// cos of the angle between the vectors a and b of a closed triangle a + b + c = 0 with sides ka, kb, kc.
double cos_between(double ka, double kb, double kc) { return cos_theta12({ka, kb, kc}); }

}  // namespace

double kernel_f2(double k1, double k2, double mu) {
  return 5.0 / 7.0 + 0.5 * mu * (k1 / k2 + k2 / k1) + 2.0 / 7.0 * mu * mu;
}

Sc01Coefficients sc01_coefficients(double n, double q, double sigma8_z) {
  // SC01's original fit (eqs. 9–13), not the Gil-Marín et al. (2012) refit.
  constexpr double a1 = 0.25, a2 = 3.5, a3 = 2.0, a4 = 1.0, a5 = 2.0, a6 = -0.2;
  // Q3 < 0 only for n > 2, far steeper than any CDM spectrum; the clamp keeps the root real.
  const double Q3 = std::max(0.0, (4.0 - std::pow(2.0, n)) / (1.0 + std::pow(2.0, n + 1.0)));
  Sc01Coefficients c;
  const double qa = std::pow(q * a1, n + a2);
  c.a = (1.0 + std::pow(sigma8_z, a6) * std::sqrt(0.7 * Q3) * qa) / (1.0 + qa);
  c.b = (1.0 + 0.2 * a3 * (n + 3.0) * std::pow(q, n + 3.0)) / (1.0 + std::pow(q, n + 3.5));
  const double qc = q * a5;
  c.c =
      (1.0 + 4.5 * a4 / (1.5 + std::pow(n + 3.0, 4)) * std::pow(qc, n + 3.0)) / (1.0 + std::pow(qc, n + 3.5));
  return c;
}

double kernel_f2_sc01(double k1, double k2, double mu, const Sc01Coefficients& c1,
                      const Sc01Coefficients& c2) {
  return 5.0 / 7.0 * c1.a * c2.a + 0.5 * mu * (k1 / k2 + k2 / k1) * c1.b * c2.b +
         2.0 / 7.0 * mu * mu * c1.c * c2.c;
}

TreeLevelModel::TreeLevelModel(const LinearPower& power, double z, double fnl, PrimordialTemplate shape)
    : power_(power), z_(z), fnl_(fnl), shape_(shape) {
  const Background& background = power.background();
  // docs/conventions.md: Theory: σ8(z) = σ8 D(z)/D(0).
  sigma8_z_ = power.sigma8(0.0) * background.growth_factor(z) / background.growth_factor(0.0);
  k_nl_ = power.nonlinear_scale(z);
}

double TreeLevelModel::primordial(const TriangleSides& t, bool no_wiggle) const {
  if (fnl_ == 0) return 0.0;
  const double P1 = power_.primordial_power(t.k1), P2 = power_.primordial_power(t.k2),
               P3 = power_.primordial_power(t.k3);
  const double B_phi = curvature_bispectrum(shape_, fnl_, P1, P2, P3);  // paper eq. 2 for local
  const auto M = [&](double k) {
    return no_wiggle ? power_.poisson_factor_no_wiggle(k, z_) : power_.poisson_factor(k, z_);
  };
  return M(t.k1) * M(t.k2) * M(t.k3) * B_phi;  // paper eq. 8
}

const std::array<GravitationalTerm, 6>& gravitational_terms() {
  // 4 k1² k2² F2 = (10/7) k1² k2² + (3/7) k3² (k1² + k2²) − (5/7)(k1⁴ + k2⁴) + (2/7) k3⁴, with
  // μ k1 k2 = (k3² − k1² − k2²)/2 in F2 (tests/test_theory.cpp checks the sum against kernel_f2).
  static const std::array<GravitationalTerm, 6> terms = {{{5.0 / 7.0, {0, 0, 0}},
                                                          {3.0 / 14.0, {-1, 0, 1}},
                                                          {3.0 / 14.0, {0, -1, 1}},
                                                          {-5.0 / 14.0, {1, -1, 0}},
                                                          {-5.0 / 14.0, {-1, 1, 0}},
                                                          {1.0 / 7.0, {-1, -1, 2}}}};
  return terms;
}

double TreeLevelModel::gravitational(const TriangleSides& t, bool no_wiggle) const {
  const auto P = [&](double k) { return no_wiggle ? power_.no_wiggle(k, z_) : power_.linear(k, z_); };
  const double P1 = P(t.k1), P2 = P(t.k2), P3 = P(t.k3);
  // paper eq. 17, the three pairs (12), (13), (23).
  return 2.0 * (kernel_f2(t.k1, t.k2, cos_between(t.k1, t.k2, t.k3)) * P1 * P2 +
                kernel_f2(t.k1, t.k3, cos_between(t.k1, t.k3, t.k2)) * P1 * P3 +
                kernel_f2(t.k2, t.k3, cos_between(t.k2, t.k3, t.k1)) * P2 * P3);
}

Sc01Coefficients TreeLevelModel::coefficients_at(double k) const {
  return sc01_coefficients(power_.no_wiggle_slope(k), k / k_nl_, sigma8_z_);
}

double TreeLevelModel::sc01(const TriangleSides& t) const {
  const double P1 = power_.linear(t.k1, z_), P2 = power_.linear(t.k2, z_), P3 = power_.linear(t.k3, z_);
  const Sc01Coefficients c1 = coefficients_at(t.k1), c2 = coefficients_at(t.k2), c3 = coefficients_at(t.k3);
  return 2.0 * (kernel_f2_sc01(t.k1, t.k2, cos_between(t.k1, t.k2, t.k3), c1, c2) * P1 * P2 +
                kernel_f2_sc01(t.k1, t.k3, cos_between(t.k1, t.k3, t.k2), c1, c3) * P1 * P3 +
                kernel_f2_sc01(t.k2, t.k3, cos_between(t.k2, t.k3, t.k1), c2, c3) * P2 * P3);
}

TreeLevelBispectrum TreeLevelModel::evaluate(const TriangleSides& t) const {
  TreeLevelBispectrum b;
  b.B0 = primordial(t);
  b.B112 = gravitational(t);
  b.B_tree = b.B0 + b.B112;
  b.B_sc01 = sc01(t);
  b.B_tree_nowiggle = primordial(t, true) + gravitational(t, true);
  return b;
}

}  // namespace bispec
