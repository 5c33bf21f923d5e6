#pragma once
// Shapes of the primordial curvature bispectrum B_Φ(k1,k2,k3) in terms of P_φ, for the initial
// bispectrum B0 = M1 M2 M3 B_Φ (paper eq. 8). Local is the paper's model (eqs. 1 and 2). The
// equilateral and orthogonal templates are not in the paper: they are the standard
// factorisable forms of Creminelli et al. (2006, JCAP 05, 004) and Senatore, Smith & Zaldarriaga
// (2010, JCAP 01, 028), normalised like local: all three equal 6 fNL P_φ(k)² at k1 = k2 = k3.
#include <array>
#include <string>
#include <vector>

namespace bispec {

enum class PrimordialTemplate { local, equilateral, orthogonal };
const char* to_string(PrimordialTemplate shape);
// "local", "equilateral" or "orthogonal"; anything else throws Error("--template", ...) listing them.
PrimordialTemplate parse_primordial_template(const std::string& name);
// The same for a file's `fnl_template` attribute: anything else throws Error(file, ...).
PrimordialTemplate primordial_template_attribute(const std::string& value, const std::string& file);

// B_Φ from P_φ at the three sides (any units; the result has units of P_φ²):
//   local:        2 fNL [P1 P2 + 2 perm.]                                                (paper eq. 2)
//   equilateral:  6 fNL [−(P1 P2 + 2 perm.) − 2 (P1 P2 P3)^{2/3} + (P1^{1/3} P2^{2/3} P3 + 5 perm.)]
//   orthogonal:   6 fNL [−3 (P1 P2 + 2 perm.) − 8 (P1 P2 P3)^{2/3} + 3 (P1^{1/3} P2^{2/3} P3 + 5 perm.)]
double curvature_bispectrum(PrimordialTemplate shape, double fnl, double P1, double P2, double P3);

// The same B_Φ as a sum of separable terms, B_Φ = fNL Σ_t c_t P1^{a_t/3} P2^{b_t/3} P3^{c_t/3}, with
// every permutation of the sides its own term (3 for local, 10 for equilateral and orthogonal).
// Each term is a product of one function of each side, so its average over a bin's fundamental
// triangles is one product of weighted shell fields (theory/binned_tree_level.hpp).
struct SeparableTerm {
  double coefficient = 0;
  std::array<int, 3> thirds{};  // the powers of P1, P2, P3, in thirds
};
std::vector<SeparableTerm> separable_terms(PrimordialTemplate shape);

}  // namespace bispec
