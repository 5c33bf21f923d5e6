#pragma once
// One-loop matter bispectrum with local primordial non-Gaussianity (paper §2.2, eq. 16; docs/conventions.md: Theory):
// the nine one-loop terms B222 B123^I B123^II B114^I (Gaussian) and B112^II B122^I B122^II B113^I
// B113^II (from the initial bispectrum B0 and trispectrum T0, paper eqs. 8, 9 and 3), in the (2π)³
// convention of one_loop_power.hpp (the paper's ∫d³q is ∫d³q/(2π)³ here), with the EdS kernels F_n of
// kernels.hpp and P the linear spectrum at z (with wiggles). With k1 + k2 + k3 = 0 and (a, b, c) the
// sides in any order:
//   B222    = 8 ∫ F2(−q, q+k1) F2(−q−k1, q−k2) F2(k2−q, q) P(q) P(|k1+q|) P(|k2−q|)
//   B123^I  = Σ_(a,b) 6 P_a ∫ F3(k_a, k_b−q, q) F2(k_b−q, q) P(|k_b−q|) P(q)          (6 ordered pairs)
//   B123^II = Σ_{a<b} F2(k_a, k_b) [P_a P13(k_b) + P_b P13(k_a)]
//   B114^I  = Σ_{a<b} 12 P_a P_b ∫ F4(q, −q, −k_a, −k_b) P(q)
//   B112^II = Σ_c ∫ F2(q, k_c−q) T0(k_a, k_b, q, k_c−q)          (c: the side at second order, 3 terms)
//   B122^I  = Σ_{a<b} F2(k_a, k_b) [P_a P12(k_b) + P_b P12(k_a)]
//   B122^II = Σ_a 4 ∫ F2(q, k_b−q) F2(k_a+q, k_b−q) B0(k_a, q, |k_a+q|) P(|k_b−q|)     (a linear, 3 terms)
//   B113^I  = (B0/2) Σ_a P13(k_a)/P_a            (= 3 B0 ∫ F3(k_c, q, −q) P(q) + 2 perm.)
//   B113^II = Σ_(a,b) 3 P_a ∫ F3(k_a, q, k_b−q) B0(k_b, q, |k_b−q|)                      (6 ordered pairs)
// P13 and P12 are those of one_loop_power.hpp. The internal P_φ of T0 (at q, k_c−q, |k_a+q|, |k_b+q|)
// are set to 0 below the infrared cutoff k_ir: the collapsed limit of the local trispectrum makes
// B112^II grow without bound (~ k_ir^{ns−1}/(1−ns)) as k_ir → 0 (docs/theory.md).
// Method (docs/theory.md): the 3-D integrals are split by a partition of unity over the seven points
// where an internal momentum vanishes, s ∈ {0, ±k1, ±k2, ±k3}: w_s(q) = |q−s|^−4 / Σ_s' |q−s'|^−4, and
// each piece is integrated in spherical coordinates centred on its point (Gauss–Legendre in ln|q−s|,
// cos θ and φ), so every integrable singularity sits at the origin of its own radial measure x² dx.
// Accuracy at resolution 1: 0.15% on every term (docs/theory.md); ~0.06 s per triangle.
#include <cstddef>

#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/one_loop_power.hpp"
#include "bispec/theory/tree_level.hpp"

namespace bispec {

struct OneLoopBispectrumTerms {
  double B222 = 0, B123I = 0, B123II = 0, B114 = 0;                 // Gaussian
  double B112II = 0, B122I = 0, B122II = 0, B113I = 0, B113II = 0;  // from B0 and T0
  double gaussian() const { return B222 + B123I + B123II + B114; }
  double non_gaussian() const { return B112II + B122I + B122II + B113I + B113II; }
  double loop() const { return gaussian() + non_gaussian(); }
};

// The one-loop P terms at the three sides, for the one-loop reduced bispectrum (docs/theory.md).
struct OneLoopBispectrumResult {
  TreeLevelBispectrum tree;
  OneLoopBispectrumTerms loop;
  double B_1loop = 0;                              // B_tree + every one-loop term (docs/conventions.md: Theory)
  double P_lin[3] = {0, 0, 0}, dP[3] = {0, 0, 0};  // P_lin and P22 + P13 + P12 at k1, k2, k3
  double Q_tree = 0, Q_1loop = 0;
};

// Q_tree = B_tree/Σ, Σ = P1P2 + P1P3 + P2P3 (paper eq. 34 with P_lin), and its one-loop expansion
// (Sefusatti 2009): Q_1loop = [B_tree + B_loop]/Σ − B_tree Σ'/Σ², Σ' = Σ_{a<b} (P_a ΔP_b + ΔP_a P_b),
// ΔP = P22 + P13 + P12.
void reduce_one_loop(OneLoopBispectrumResult& r);

// The 3-D integrals of one triangle at z from those at z_ref, `d_ratio` = D(z)/D(z_ref). With the
// EdS kernels every linear field carries one power of D: P ∝ D², B0 ∝ D³ and T0 ∝ D⁴, so the
// Gaussian terms scale as d_ratio⁶, B112^II as d_ratio⁴, and B122^II, B113^II as d_ratio⁵. The
// quadrature nodes do not depend on z, so this equals integrating at z to rounding (docs/theory.md).
OneLoopBispectrumTerms growth_scaled(const OneLoopBispectrumTerms& at_ref, double d_ratio);

class OneLoopBispectrumModel {
 public:
  // Local template only (T0, paper eq. 3). `k_max`: the largest side that will be evaluated;
  // `k_ir` > 0 the infrared cutoff of B112^II (0, none, is allowed only at fnl = 0, where it vanishes);
  // `resolution` >= 1 multiplies every panel count.
  OneLoopBispectrumModel(const LinearPower& power, double z, double fnl, double k_max, double k_ir,
                         int resolution = 1);

  // Every term; B123^II, B122^I and B113^I in their factorised forms (P13, P12).
  OneLoopBispectrumResult evaluate(const TriangleSides& t) const;
  // The same from given 3-D integrals (those of `integrals`, e.g. another redshift's scaled by
  // growth_scaled); the tree level, P_lin and the one-loop P at the sides are this model's.
  OneLoopBispectrumResult evaluate(const TriangleSides& t, const OneLoopBispectrumTerms& integrals) const;
  // The terms that are 3-D integrals, B222 B123^I B114^I B112^II B122^II B113^II (the others 0): all
  // but a few per cent of a triangle's cost.
  OneLoopBispectrumTerms integrals(const TriangleSides& t) const { return integrate(t, false); }
  // The nine terms with B123^II and B122^I from their 3-D integral forms instead (for tests).
  OneLoopBispectrumTerms integral_forms(const TriangleSides& t) const;

  const OneLoopPowerModel& power_model() const { return power_model_; }
  const TabulatedLinearPower& table() const { return power_model_.table(); }
  double k_ir() const { return k_ir_; }
  double fnl() const { return fnl_; }

 private:
  // The 3-D integrals; with `integral_forms` also B123^II and B122^I (else left 0).
  OneLoopBispectrumTerms integrate(const TriangleSides& t, bool integral_forms) const;

  double z_, fnl_, k_max_, k_ir_;
  int resolution_;
  OneLoopPowerModel power_model_;
  TreeLevelModel tree_model_;
};

}  // namespace bispec
