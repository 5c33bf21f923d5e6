#pragma once
// Fixed-order composite Gauss–Legendre quadrature, private to src/theory. The integrands here (growth
// integral, σ8 top-hat, ...) are smooth on the intervals they are given, so a fixed rule with enough
// panels is accurate to ~1e-10 and, unlike an adaptive rule, costs the same for every call.
#include <array>
#include <cstddef>

namespace bispec::theory_detail {

// ∫_a^b g(x) dx with `panels` equal panels of the 8-point Gauss–Legendre rule.
template <class Integrand>
double integrate(const Integrand& g, double a, double b, std::size_t panels) {
  // Nodes and weights of the 8-point rule on [-1, 1] (Abramowitz & Stegun Table 25.4).
  static constexpr std::array<double, 4> nodes = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                                  0.9602898564975363};
  static constexpr std::array<double, 4> weights = {0.3626837833783620, 0.3137066458778873,
                                                    0.2223810344533745, 0.1012285362903763};
  const double width = (b - a) / static_cast<double>(panels);
  double sum = 0;
  for (std::size_t p = 0; p < panels; ++p) {
    const double centre = a + (static_cast<double>(p) + 0.5) * width;
    const double half = 0.5 * width;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      sum += weights[i] * half * (g(centre - half * nodes[i]) + g(centre + half * nodes[i]));
  }
  return sum;
}

}  // namespace bispec::theory_detail
