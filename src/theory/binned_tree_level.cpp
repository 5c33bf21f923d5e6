#include "bispec/theory/binned_tree_level.hpp"

#include <array>
#include <climits>
#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "bispec/core/error.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/shells/shell_grid.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "bispec/theory/tree_level.hpp"
#include "bispec/triangles/cell_folding.hpp"

namespace bispec {

namespace {

// The group size for bispectrum_mode_sums (0: all bins at once) that keeps the shell fields held at
// once below `budget` bytes per rank: every distinct leg's folded double field of every bin when they
// fit, else 3 groups of as many bins as fit (triangles/shell_groups.hpp). The same on every rank.
// Collective; an Error on every rank when not even 3 single-bin groups fit.
int group_size(const std::vector<LegTriple>& products, const Binning& grid, const SlabLayout& layout,
               double budget, MPI_Comm comm) {
  std::set<std::string> legs;
  for (const LegTriple& p : products)
    for (const Leg* l : {&p.a, &p.b, &p.c}) legs.insert(l->weight.name());
  double field = folded_field_bytes(layout);
  MPI_Allreduce(MPI_IN_PLACE, &field, 1, MPI_DOUBLE, MPI_MAX, comm);
  const double per_bin = static_cast<double>(legs.size()) * field;
  if (per_bin * grid.n_bispec <= budget) return 0;
  const int size = static_cast<int>(budget / (3 * per_bin));
  if (size < 1)
    throw Error("--bin-average",
                "needs " + std::to_string(static_cast<long long>(3 * per_bin / 1e6)) + " MB per rank for " +
                    std::to_string(legs.size()) + " weighted shells on " + std::to_string(grid.ngrid) +
                    "^3, over its budget of " + std::to_string(static_cast<long long>(budget / 1e6)) +
                    " MB: run on more ranks, or measure with a smaller --kmax");
  return size;
}

}  // namespace

BinnedTreeLevel bin_averaged_tree_level(const LinearPower& power, double z, double fnl,
                                        PrimordialTemplate shape, const Binning& binning,
                                        const std::vector<Triangle>& triangles, MPI_Comm comm,
                                        double shell_field_budget) {
  // Every side of a fundamental triangle is below kmax, so on M > 3 kmax/k_f the shell products
  // close exactly the triangles q1 + q2 + q3 = 0 (docs/conventions.md: Shells, "Shell grid").
  const int m = shell_grid_size(INT_MAX, binning.hi(binning.n_bispec - 1));
  const Binning grid = on_shell_grid(binning, m);
  const SlabLayout layout = make_slab_layout(m, comm);
  const ShellModes shells = collect_shell_modes(layout, grid);
  const double kf = binning.kf();
  // A leg weighted by g(k) at k = |q| k_f; `name` identifies g (legs of one name share shell fields).
  const auto leg = [kf](const std::string& name, std::function<double(double)> g) {
    return Leg{nullptr, ModeWeight::isotropic(name, [kf, g = std::move(g)](double n) { return g(n * kf); })};
  };
  // B0: M(k) P_φ(k)^{a/3} on each leg (paper eq. 8).
  const auto primordial_leg = [&](int thirds) {
    return leg("M P_phi^(" + std::to_string(thirds) + "/3)", [&power, z, thirds](double k) {
      return power.poisson_factor(k, z) * std::pow(power.primordial_power(k), thirds / 3.0);
    });
  };
  // B112: P(k) k^{2a} on the pair's legs, k^{2c} on the third (paper eq. 17).
  const auto power_leg = [&](int half_power) {
    return leg("P k^(" + std::to_string(2 * half_power) + ")", [&power, z, half_power](double k) {
      return power.linear(k, z) * std::pow(k, 2 * half_power);
    });
  };
  const auto side_leg = [&](int half_power) {
    return half_power == 0 ? Leg{}
                           : leg("k^(" + std::to_string(2 * half_power) + ")",
                                 [half_power](double k) { return std::pow(k, 2 * half_power); });
  };

  // Products in order: the count N_tri, B0's terms, B112's terms.
  std::vector<LegTriple> products = {{Leg{}, Leg{}, Leg{}}};
  std::vector<double> coefficients = {0.0};
  if (fnl != 0)
    for (const SeparableTerm& t : separable_terms(shape)) {
      products.push_back(
          {primordial_leg(t.thirds[0]), primordial_leg(t.thirds[1]), primordial_leg(t.thirds[2])});
      coefficients.push_back(fnl * t.coefficient);
    }
  const std::size_t first_gravitational = products.size();
  // The pairs (1,2), (1,3), (2,3) with the third side c.
  const std::array<std::array<int, 3>, 3> pairs = {{{0, 1, 2}, {0, 2, 1}, {1, 2, 0}}};
  for (const auto& pair : pairs)
    for (const GravitationalTerm& t : gravitational_terms()) {
      std::array<Leg, 3> legs;
      legs[static_cast<std::size_t>(pair[0])] = power_leg(t.half_powers[0]);
      legs[static_cast<std::size_t>(pair[1])] = power_leg(t.half_powers[1]);
      legs[static_cast<std::size_t>(pair[2])] = side_leg(t.half_powers[2]);
      products.push_back({legs[0], legs[1], legs[2]});
      coefficients.push_back(t.coefficient);
    }
  const std::vector<std::vector<double>> sums =
      bispectrum_mode_sums(products, layout, grid, shells, triangles, Precision::Double, comm,
                           group_size(products, grid, layout, shell_field_budget, comm));
  BinnedTreeLevel out{std::vector<double>(triangles.size(), 0.0), std::vector<double>(triangles.size(), 0.0)};
  for (std::size_t r = 0; r < triangles.size(); ++r) {
    // The count is N_tri in the sums' normalisation, which the ratios do not depend on.
    const double count = sums[0][r];
    if (!(count > 0)) {
      out.B0[r] = out.B112[r] = std::nan("");
      continue;
    }
    for (std::size_t p = 1; p < products.size(); ++p)
      (p < first_gravitational ? out.B0 : out.B112)[r] += coefficients[p] * sums[p][r] / count;
  }
  return out;
}

}  // namespace bispec
