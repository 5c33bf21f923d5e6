#pragma once
// Tree-level matter bispectrum with local primordial non-Gaussianity (paper §2, docs/conventions.md: Initial conditions and Theory), and the
// Scoccimarro & Couchman (2001, MNRAS 325, 1312; "SC01") fitting formula for Gaussian initial
// conditions. Triangles are given by their sides; k in h/Mpc, B in (Mpc/h)⁶.
#include <array>

#include "bispec/math/orientation.hpp"  // TriangleSides, cos_theta12
#include "bispec/theory/linear_power.hpp"
#include "bispec/math/primordial_templates.hpp"

namespace bispec {

// The second-order PT kernel, F2 = 5/7 + (μ/2)(k1/k2 + k2/k1) + (2/7) μ² (e.g. Bernardeau et al. 2002).
double kernel_f2(double k1, double k2, double mu);

// 2 F2(k1, k2) P1 P2 of a closed triangle in its sides alone (k1·k2 = (k3² − k1² − k2²)/2):
//   2 F2 P1 P2 = Σ_t c_t (P1 k1^{2 a_t}) (P2 k2^{2 b_t}) k3^{2 c_t}
//             = [5/7 + (3/14)(k3²/k1² + k3²/k2²) − (5/14)(k1²/k2² + k2²/k1²) + (1/7) k3⁴/(k1² k2²)] P1 P2,
// six terms, each a product of one function of each side, so that its average over a bin's
// fundamental triangles is one product of weighted shell fields (theory/binned_tree_level.hpp).
struct GravitationalTerm {
  double coefficient = 0;
  std::array<int, 3> half_powers{};  // a_t, b_t, c_t: the powers of k1², k2², k3²
};
const std::array<GravitationalTerm, 6>& gravitational_terms();

// SC01 eqs. 9–13 (§3) with their original coefficients a1..a6 = 0.25, 3.5, 2, 1, 2, −0.2:
//   a = [1 + σ8(z)^{a6} √(0.7 Q3(n)) (q a1)^{n+a2}] / [1 + (q a1)^{n+a2}],
//   b = [1 + 0.2 a3 (n+3) q^{n+3}] / [1 + q^{n+3.5}],
//   c = [1 + 4.5 a4 / (1.5 + (n+3)⁴) (q a5)^{n+3}] / [1 + (q a5)^{n+3.5}],
// with Q3(n) = (4 − 2ⁿ)/(1 + 2^{n+1}), q = k/k_nl, n the no-wiggle slope at k (docs/conventions.md: Theory).
struct Sc01Coefficients {
  double a = 1, b = 1, c = 1;
};
Sc01Coefficients sc01_coefficients(double n, double q, double sigma8_z);

// SC01 §3: F2_eff = (5/7) a1 a2 + (μ/2)(k1/k2 + k2/k1) b1 b2 + (2/7) μ² c1 c2.
double kernel_f2_sc01(double k1, double k2, double mu, const Sc01Coefficients& c1,
                      const Sc01Coefficients& c2);

struct TreeLevelBispectrum {
  double B0 = 0;      // primordial, paper eq. 8 with eq. 2
  double B112 = 0;    // gravitational, paper eq. 17
  double B_tree = 0;  // B0 + B112
  double B_sc01 = 0;  // SC01, Gaussian initial conditions (no B0 term)
  // B0 + B112 with the no-wiggle linear spectrum (M and P from EH98's no-wiggle T): the smooth
  // reference the paper's figures divide by.
  double B_tree_nowiggle = 0;
};

// Everything that depends on z only once (D, σ8(z), k_nl), for evaluating many triangles.
class TreeLevelModel {
 public:
  // `shape` chooses B_Φ in B0 (primordial_templates.hpp); local is the paper's.
  TreeLevelModel(const LinearPower& power, double z, double fnl,
                 PrimordialTemplate shape = PrimordialTemplate::local);

  // B0 = M1 M2 M3 B_Φ (paper eq. 8), for local B_Φ = 2 fNL [P_φ1 P_φ2 + 2 perm.] (eq. 2; docs/conventions.md: Initial conditions).
  // With `no_wiggle`, M from the no-wiggle transfer function.
  double primordial(const TriangleSides& t, bool no_wiggle = false) const;
  // B112^I = 2 F2(k1,k2) P(k1) P(k2) + 2 perm. with the linear P (paper eq. 17), or P_nowiggle.
  double gravitational(const TriangleSides& t, bool no_wiggle = false) const;
  // 2 F2_eff(k1,k2) P(k1) P(k2) + 2 perm. with F2_eff of SC01 and the linear P with wiggles (docs/conventions.md: Theory).
  double sc01(const TriangleSides& t) const;
  TreeLevelBispectrum evaluate(const TriangleSides& t) const;

  double sigma8_z() const { return sigma8_z_; }
  double k_nl() const { return k_nl_; }
  Sc01Coefficients coefficients_at(double k) const;

 private:
  const LinearPower& power_;
  double z_, fnl_, sigma8_z_, k_nl_;
  PrimordialTemplate shape_;
};

}  // namespace bispec
