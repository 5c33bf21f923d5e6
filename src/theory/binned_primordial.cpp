#include "bispec/theory/binned_primordial.hpp"

#include <climits>
#include <cmath>
#include <string>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/shells/shell_grid.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

std::vector<double> bin_averaged_primordial(const LinearPower& power, double z, double fnl,
                                            PrimordialTemplate shape, const Binning& binning,
                                            const std::vector<Triangle>& triangles, MPI_Comm comm) {
  // Every side of a fundamental triangle is below kmax, so on M > 3 kmax/k_f the shell products
  // close exactly the triangles q1 + q2 + q3 = 0 (docs/conventions.md: Shells, "Shell grid").
  const int m = shell_grid_size(INT_MAX, binning.hi(binning.n_bispec - 1));
  const Binning grid = on_shell_grid(binning, m);
  const SlabLayout layout = make_slab_layout(m, comm);
  const ShellModes shells = collect_shell_modes(layout, grid);
  const double kf = binning.kf();
  // w_a(q) = M(k) P_φ(k)^{a/3} at k = |q| k_f (paper eq. 8), one leg per power a of the terms.
  const auto leg = [&](int thirds) {
    return Leg{nullptr, ModeWeight::isotropic("M P_phi^(" + std::to_string(thirds) + "/3)",
                                              [&power, z, kf, thirds](double n) {
                                                const double k = n * kf;
                                                return power.poisson_factor(k, z) *
                                                       std::pow(power.primordial_power(k), thirds / 3.0);
                                              })};
  };
  const std::vector<SeparableTerm> terms = separable_terms(shape);
  std::vector<LegTriple> products = {{Leg{}, Leg{}, Leg{}}};  // the count N_tri
  for (const SeparableTerm& t : terms)
    products.push_back({leg(t.thirds[0]), leg(t.thirds[1]), leg(t.thirds[2])});
  const std::vector<std::vector<double>> sums =
      bispectrum_mode_sums(products, layout, grid, shells, triangles, Precision::Double, comm);
  std::vector<double> b0(triangles.size());
  for (std::size_t r = 0; r < triangles.size(); ++r) {
    // The count is N_tri in the sums' normalisation, which the ratio below does not depend on.
    const double count = sums[0][r];
    if (!(count > 0)) {
      b0[r] = std::nan("");
      continue;
    }
    double sum = 0;
    for (std::size_t t = 0; t < terms.size(); ++t) sum += terms[t].coefficient * sums[t + 1][r];
    b0[r] = fnl * sum / count;
  }
  return b0;
}

}  // namespace bispec
