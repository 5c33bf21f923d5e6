#include "bispec/math/primordial_templates.hpp"

#include <cmath>

#include "bispec/core/error.hpp"

namespace bispec {

const char* to_string(PrimordialTemplate shape) {
  switch (shape) {
    case PrimordialTemplate::local:
      return "local";
    case PrimordialTemplate::equilateral:
      return "equilateral";
    case PrimordialTemplate::orthogonal:
      return "orthogonal";
  }
  return "?";
}

namespace {

// The template named `name`, or what to throw about it.
PrimordialTemplate named_template(const std::string& name, const std::string& where,
                                  const std::string& what) {
  for (const PrimordialTemplate shape :
       {PrimordialTemplate::local, PrimordialTemplate::equilateral, PrimordialTemplate::orthogonal})
    if (name == to_string(shape)) return shape;
  throw Error(where, what + " '" + name + "'; known: local, equilateral, orthogonal");
}

}  // namespace

PrimordialTemplate parse_primordial_template(const std::string& name) {
  return named_template(name, "--template", "unknown primordial template");
}

PrimordialTemplate primordial_template_attribute(const std::string& value, const std::string& file) {
  return named_template(value, file, "attribute fnl_template names an unknown primordial template");
}

double curvature_bispectrum(PrimordialTemplate shape, double fnl, double P1, double P2, double P3) {
  const double pairs = P1 * P2 + P1 * P3 + P2 * P3;
  if (shape == PrimordialTemplate::local) return 2.0 * fnl * pairs;  // paper eq. 2
  const double c1 = std::cbrt(P1), c2 = std::cbrt(P2), c3 = std::cbrt(P3);
  // (P1 P2 P3)^{2/3} and the six P_a^{1/3} P_b^{2/3} P_c, (a, b, c) the permutations of (1, 2, 3).
  const double product = c1 * c1 * c2 * c2 * c3 * c3;
  const double mixed = c1 * c2 * c2 * P3 + c1 * c3 * c3 * P2 + c2 * c1 * c1 * P3 + c2 * c3 * c3 * P1 +
                       c3 * c1 * c1 * P2 + c3 * c2 * c2 * P1;
  if (shape == PrimordialTemplate::equilateral)  // Creminelli et al. (2006)
    return 6.0 * fnl * (-pairs - 2.0 * product + mixed);
  return 6.0 * fnl * (-3.0 * pairs - 8.0 * product + 3.0 * mixed);  // Senatore et al. (2010)
}

std::vector<SeparableTerm> separable_terms(PrimordialTemplate shape) {
  // The three pairs P_a P_b, and the six P_a^{1/3} P_b^{2/3} P_c.
  const std::array<std::array<int, 3>, 3> pairs = {{{3, 3, 0}, {3, 0, 3}, {0, 3, 3}}};
  const std::array<std::array<int, 3>, 6> mixed = {
      {{1, 2, 3}, {1, 3, 2}, {2, 1, 3}, {3, 1, 2}, {2, 3, 1}, {3, 2, 1}}};
  std::vector<SeparableTerm> terms;
  if (shape == PrimordialTemplate::local) {  // paper eq. 2
    for (const auto& p : pairs) terms.push_back({2.0, p});
    return terms;
  }
  // Creminelli et al. (2006): 6 [−pairs − 2 (P1 P2 P3)^{2/3} + mixed]; Senatore et al. (2010):
  // 6 [−3 pairs − 8 (P1 P2 P3)^{2/3} + 3 mixed].
  const bool equilateral = shape == PrimordialTemplate::equilateral;
  const double c_pairs = equilateral ? -6.0 : -18.0, c_product = equilateral ? -12.0 : -48.0,
               c_mixed = equilateral ? 6.0 : 18.0;
  for (const auto& p : pairs) terms.push_back({c_pairs, p});
  terms.push_back({c_product, {2, 2, 2}});
  for (const auto& p : mixed) terms.push_back({c_mixed, p});
  return terms;
}

}  // namespace bispec
