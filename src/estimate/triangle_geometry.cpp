#include "bispec/estimate/triangle_geometry.hpp"

#include <cmath>
#include <optional>

#include "bispec/core/error.hpp"
#include "bispec/shells/shell_fields.hpp"
#include "bispec/triangles/shell_groups.hpp"

namespace bispec {

namespace {
void reduce(std::vector<double>& v, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_SUM, comm);
}
}  // namespace

TriangleGeometry compute_triangle_geometry(const SlabLayout& layout, const Binning& binning,
                                           const ShellModes& shells, const std::vector<Triangle>& triangles,
                                           MPI_Comm comm, int group_size, const std::array<ModeWeight, 3>& weights,
                                           const FftPlanning& planning) {
  const int nb = binning.n_bispec;
  const double n3 = std::pow(static_cast<double>(layout.n), 3);
  const std::vector<GroupPass> passes = group_passes(triangles, nb, group_size > 0 ? group_size : nb);
  // Per leg a: I_a = Σ w_a e^{ikx}, W_a = Σ w_a |n| e^{ikx}, R_a = Σ w_a |n|^{-1} e^{ikx} and
  // S_a = Σ w_a |n|^2 e^{ikx}; with w = 1 the three legs' fields are one set.
  std::array<Leg, 3> I, W, R, S;
  for (std::size_t a = 0; a < 3; ++a) {
    I[a] = {nullptr, weights[a]};
    W[a] = {nullptr, weights[a] * ModeWeight::k()};
    R[a] = {nullptr, weights[a] * ModeWeight::inverse_k()};
    S[a] = {nullptr, weights[a] * ModeWeight::k_squared()};
  }
  const bool unit = weights[0].is_unit() && weights[1].is_unit() && weights[2].is_unit();
  std::vector<LegTriple> stage1 = {{I[0], I[1], I[2]}, {W[0], I[1], I[2]}, {I[0], W[1], I[2]},
                                   {I[0], I[1], W[2]}, {W[0], R[1], I[2]}, {R[0], W[1], I[2]}};
  if (!unit) stage1.push_back({Leg{}, Leg{}, Leg{}});  // the exact count N_tri beside the weighted one
  const std::vector<LegTriple> stage2 = {{R[0], R[1], S[2]}};
  // Isotropic weights: every field is summed over the folded cells only, 1/8 of the mesh.
  bool isotropic = true;
  for (const LegTriple& p : stage1) isotropic = isotropic && p.isotropic();
  for (const LegTriple& p : stage2) isotropic = isotropic && p.isotropic();
  // Fields that are not folded are made real a chunk of rows at a time.
  const PrunedShellFft<double> fft(layout, comm, shells.band, planning, isotropic ? 0 : shell_chunk_rows(layout));
  std::optional<CellFolding> folding;
  if (isotropic) folding.emplace(fft.output_layout());
  ShellFieldCache<double> cache(layout, fft, shells, folding ? &*folding : nullptr);

  std::vector<std::vector<double>> first = grouped_triangle_sums(cache, passes, triangles, nb, stage1);
  // Stage 2 needs R and S: require() frees I and W first, and keeps the R fields of the last pass
  // (all of them without groups).
  std::vector<double> q3sq_over_q1q2 = grouped_triangle_sums(cache, passes, triangles, nb, stage2).front();
  for (auto& v : first) reduce(v, comm);
  reduce(q3sq_over_q1q2, comm);
  const std::vector<double>&weighted = first[0], &q1 = first[1], &q2 = first[2], &q3 = first[3],
                       &q1_over_q2 = first[4], &q2_over_q1 = first[5], &count = unit ? first[0] : first[6];

  TriangleGeometry g;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const double c = count[t] / n3;
    const auto exact = static_cast<std::int64_t>(std::llround(c));
    // The products are exact integers up to round-off; a large residual means lost precision.
    if (std::abs(c - static_cast<double>(exact)) > 0.25 + 1e-9 * std::abs(c))
      throw Error("triangle counts", "round-off too large to give exact triangle counts");
    g.ntri.push_back(exact);
    const double w = unit ? static_cast<double>(exact) : weighted[t] / n3;
    const double norm = exact > 0 ? 1.0 / (n3 * w) : NAN;
    g.k1_eff.push_back(q1[t] * norm);
    g.k2_eff.push_back(q2[t] * norm);
    g.k3_eff.push_back(q3[t] * norm);
    // cos θ12 = (q3² − q1² − q2²) / (2 q1 q2) on each fundamental triangle (docs/conventions.md: Triangles).
    g.cos12_eff.push_back(0.5 * (q3sq_over_q1q2[t] - q1_over_q2[t] - q2_over_q1[t]) * norm);
  }
  return g;
}

}  // namespace bispec
