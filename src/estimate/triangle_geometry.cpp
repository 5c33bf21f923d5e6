#include "bispec/estimate/triangle_geometry.hpp"

#include <cmath>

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
                                           MPI_Comm comm, int group_size, const FftPlanning& planning) {
  const int nb = binning.n_bispec;
  const PrunedShellFft<double> fft(layout, comm, shells.band, planning);
  const double n3 = std::pow(static_cast<double>(layout.n), 3);
  const std::vector<GroupPass> passes = group_passes(triangles, nb, group_size > 0 ? group_size : nb);
  // Every field here is isotropic: summed over the folded cells only, 1/8 of the mesh.
  const CellFolding folding(layout, [&fft](std::ptrdiff_t row) { return fft.pencil_of_row(row); });
  ShellFieldCache<double> cache(layout, fft, shells, nullptr, &folding);
  using W = ShellWeight;

  // Stage 1: I = Σ e^{ikx}, W = Σ |n| e^{ikx}, R = Σ |n|^{-1} e^{ikx} per bin.
  std::vector<std::vector<double>> first =
      grouped_triangle_sums(cache, passes, triangles, nb, {W::Unit, W::K, W::InverseK},
                            {{W::Unit, W::Unit, W::Unit},
                             {W::K, W::Unit, W::Unit},
                             {W::Unit, W::K, W::Unit},
                             {W::Unit, W::Unit, W::K},
                             {W::K, W::InverseK, W::Unit},
                             {W::InverseK, W::K, W::Unit}});
  // Stage 2 needs R and S = Σ |n|^2 e^{ikx}: require() frees I and W first, and keeps the R fields
  // of the last pass (all of them without groups).
  std::vector<double> q3sq_over_q1q2 =
      grouped_triangle_sums(cache, passes, triangles, nb, {W::InverseK, W::KSquared},
                            {{W::InverseK, W::InverseK, W::KSquared}})
          .front();
  std::vector<double>&count = first[0], &q1 = first[1], &q2 = first[2], &q3 = first[3], &q1_over_q2 = first[4],
                       &q2_over_q1 = first[5];
  for (auto* v : {&count, &q1, &q2, &q3, &q1_over_q2, &q2_over_q1, &q3sq_over_q1q2}) reduce(*v, comm);

  TriangleGeometry g;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const double c = count[t] / n3;
    const auto exact = static_cast<std::int64_t>(std::llround(c));
    // The products are exact integers up to round-off; a large residual means lost precision.
    if (std::abs(c - static_cast<double>(exact)) > 0.25 + 1e-9 * std::abs(c))
      throw Error("triangle counts", "round-off too large to give exact triangle counts");
    g.ntri.push_back(exact);
    const double norm = exact > 0 ? 1.0 / (n3 * static_cast<double>(exact)) : NAN;
    g.k1_eff.push_back(q1[t] * norm);
    g.k2_eff.push_back(q2[t] * norm);
    g.k3_eff.push_back(q3[t] * norm);
    // cos θ12 = (q3² − q1² − q2²) / (2 q1 q2) on each fundamental triangle (docs/conventions.md: Triangles).
    g.cos12_eff.push_back(0.5 * (q3sq_over_q1q2[t] - q1_over_q2[t] - q2_over_q1[t]) * norm);
  }
  return g;
}

}  // namespace bispec
