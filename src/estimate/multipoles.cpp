#include "bispec/estimate/multipoles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "bispec/core/error.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/math/legendre.hpp"

namespace bispec {

ModeWeight legendre_weight(int ell, int axis) {
  if (ell == 0) return ModeWeight();
  return ModeWeight::anisotropic(
      "L" + std::to_string(ell) + "(mu_" + std::to_string(axis) + ")", [ell, axis](const ModeVector& n) {
        const std::int64_t along = axis == 0 ? n.nx : axis == 1 ? n.ny : n.nz;
        return n.norm > 0 ? legendre(ell, static_cast<double>(along) / n.norm) : 0.0;
      });
}

std::vector<MultipoleLeg> bispectrum_multipoles(const std::vector<int>& ells) {
  std::vector<MultipoleLeg> out;
  for (int ell : ells)
    if (ell > 0)
      for (int leg = 0; leg < multipole_legs(ell); ++leg) out.push_back({ell, leg});
  return out;
}

std::vector<LegTriple> multipole_products(const std::array<const SlabField<double>*, 3>& legs, int axis,
                                          const std::vector<MultipoleLeg>& multipoles) {
  std::vector<LegTriple> products;
  for (const MultipoleLeg& m : multipoles) {
    std::array<Leg, 3> weighted = {Leg{legs[0], ModeWeight()}, Leg{legs[1], ModeWeight()},
                                   Leg{legs[2], ModeWeight()}};
    weighted[static_cast<std::size_t>(m.leg)].weight = legendre_weight(m.ell, axis);
    products.push_back({weighted[0], weighted[1], weighted[2]});
  }
  return products;
}

std::vector<LegTriple> multipole_products(const SlabField<double>& delta, int axis,
                                          const std::vector<MultipoleLeg>& multipoles) {
  return multipole_products({&delta, &delta, &delta}, axis, multipoles);
}

void add_power_multipoles(PowerSpectrumTable& table, const SlabField<double>& a, const SlabField<double>& b,
                          const Binning& binning, double p_shot, int axis, const std::vector<int>& ells,
                          MPI_Comm comm) {
  // docs/conventions.md: Redshift space: (2 ell + 1) times the L_ell-weighted shell mean, every order
  // from one pass over the modes.
  std::vector<ModeWeight> weights;
  for (int ell : ells) weights.push_back(legendre_weight(ell, axis));
  const std::vector<PowerSpectrumTable> weighted = measure_cross_power(a, b, binning, p_shot, comm, weights);
  for (std::size_t k = 0; k < ells.size(); ++k) {
    std::vector<double>& column = power_multipole(table, ells[k]);
    column.clear();
    for (double p : weighted[k].P) column.push_back((2.0 * ells[k] + 1.0) * p);
  }
}

void add_power_multipoles(PowerSpectrumTable& table, const SlabField<double>& delta, const Binning& binning,
                          double p_shot, int axis, const std::vector<int>& ells, MPI_Comm comm) {
  add_power_multipoles(table, delta, delta, binning, p_shot, axis, ells, comm);
}

void add_bispectrum_multipoles(BispectrumTable& table, const std::vector<Triangle>& triangles,
                               const Binning& binning, const TriangleGeometry& geometry,
                               const std::vector<int>& ells, const std::vector<MultipoleLeg>& multipoles,
                               const std::vector<std::vector<double>>& mode_sums, const InputSpectra& inputs,
                               const std::array<int, 3>& legs) {
  if (std::find(ells.begin(), ells.end(), 0) != ells.end()) {
    bispectrum_multipole(table, 0, 0) = table.B;  // L_0 = 1
    bispectrum_multipole(table, 0, 0, MultipolePart::shot) = table.B_shot;
  }
  const double volume = binning.box * binning.box * binning.box;
  const auto input = [&](int a) { return static_cast<std::size_t>(legs[static_cast<std::size_t>(a)]); };
  for (std::size_t m = 0; m < multipoles.size(); ++m) {
    const int ell = multipoles[m].ell, j = multipoles[m].leg;
    std::vector<double>& column = bispectrum_multipole(table, ell, j);
    std::vector<double>& shot_column = bispectrum_multipole(table, ell, j, MultipolePart::shot);
    column.clear();
    shot_column.clear();
    // P_ell of the inputs of legs a and c.
    const auto p_ell = [&](int a, int c) -> const std::vector<double>& {
      const PowerSpectrumTable& power = inputs.power[input(a)][input(c)];
      const std::vector<double>& p = power_multipole(power, ell);
      if (p.size() != power.P.size())
        throw Error("multipoles", "B" + std::to_string(ell) + " needs P" + std::to_string(ell));
      return p;
    };
    for (std::size_t r = 0; r < triangles.size(); ++r) {
      const std::int64_t ntri = geometry.ntri[r];
      if (ntri <= 0) continue;  // the rows of assemble_bispectrum
      const Triangle& tri = triangles[r];
      const std::array<int, 3> bins = {tri.i, tri.j, tri.l};
      const std::array<double, 3> k = {geometry.k1_eff[r], geometry.k2_eff[r], geometry.k3_eff[r]};
      // docs/conventions.md: Redshift space: for ell > 0, B_ell^(j)_shot = Σ_c [legs a, b ≠ c on one
      // tracer] P_shot P_ell,{X_a X_c}(k_c) L_ell(cos θ_jc), with cos θ_jc from the effective sides
      // (q1 + q2 + q3 = 0) and cos θ_jj = 1; for one input P_shot Σ_c P_ell(k_c) L_ell(cos θ_jc).
      double b_shot = 0;
      for (int c = 0; c < 3; ++c) {
        const int a = (c + 1) % 3, b = (c + 2) % 3;
        const double shared =
            inputs.pair_shot(legs[static_cast<std::size_t>(a)], legs[static_cast<std::size_t>(b)]);
        if (!(shared > 0)) continue;
        double cos_jc = 1.0;
        if (c != j) {
          const int o = 3 - c - j;
          const double kc = k[static_cast<std::size_t>(c)], kj = k[static_cast<std::size_t>(j)],
                       ko = k[static_cast<std::size_t>(o)];
          cos_jc = std::clamp((ko * ko - kc * kc - kj * kj) / (2.0 * kc * kj), -1.0, 1.0);
        }
        b_shot += shared * p_ell(a, c)[static_cast<std::size_t>(bins[static_cast<std::size_t>(c)])] *
                  legendre(ell, cos_jc);
      }
      const double b =
          (2.0 * ell + 1.0) * volume * volume * mode_sums[m][r] / static_cast<double>(ntri) - b_shot;
      column.push_back(b);
      shot_column.push_back(b_shot);
    }
  }
}

void add_bispectrum_multipoles(BispectrumTable& table, const std::vector<Triangle>& triangles,
                               const Binning& binning, const TriangleGeometry& geometry,
                               const std::vector<int>& ells, const std::vector<MultipoleLeg>& multipoles,
                               const std::vector<std::vector<double>>& mode_sums,
                               const PowerSpectrumTable& power, const ShotNoise& shot) {
  add_bispectrum_multipoles(table, triangles, binning, geometry, ells, multipoles, mode_sums,
                            one_input(power, shot), {0, 0, 0});
}

}  // namespace bispec
