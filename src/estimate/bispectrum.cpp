#include "bispec/estimate/bispectrum.hpp"

#include <cmath>

#include "bispec/shells/shell_fields.hpp"
#include "bispec/triangles/shell_groups.hpp"

namespace bispec {

namespace {
template <class T>
std::vector<double> mode_sums_in(const SlabField<double>& delta, const Binning& binning, const ShellModes& shells,
                                 const std::vector<Triangle>& triangles, int group_size, MPI_Comm comm,
                                 BispectrumWork* work, const FftPlanning& planning) {
  const SlabLayout& layout = delta.layout();
  const double plan_start = MPI_Wtime();
  const PrunedShellFft<T> fft(layout, comm, shells.band, planning);
  const double plan_seconds = MPI_Wtime() - plan_start;
  ShellFieldCache<T> cache(layout, fft, shells, &delta);
  const int nb = binning.n_bispec;
  const std::vector<GroupPass> passes = group_passes(triangles, nb, group_size > 0 ? group_size : nb);
  KernelWork kernel;
  std::vector<double> sums = grouped_triangle_sums(cache, passes, triangles, nb, {ShellWeight::Delta},
                                                   {{ShellWeight::Delta, ShellWeight::Delta, ShellWeight::Delta}},
                                                   &kernel)
                                 .front();
  if (work) *work = {plan_seconds, cache.build_seconds(), kernel.seconds, kernel.flops};
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM, comm);
  const double n3 = std::pow(static_cast<double>(layout.n), 3);
  for (double& s : sums) s /= n3;
  return sums;
}
}  // namespace

std::vector<double> bispectrum_mode_sums(const SlabField<double>& delta, const Binning& binning,
                                         const ShellModes& shells, const std::vector<Triangle>& triangles,
                                         Precision precision, MPI_Comm comm, int group_size,
                                         BispectrumWork* work, const FftPlanning& planning) {
  if (precision == Precision::Double)
    return mode_sums_in<double>(delta, binning, shells, triangles, group_size, comm, work, planning);
  return mode_sums_in<float>(delta, binning, shells, triangles, group_size, comm, work, planning);
}

BispectrumTable assemble_bispectrum(const std::vector<Triangle>& triangles, const Binning& binning,
                                    const TriangleGeometry& geometry, const std::vector<double>& mode_sums,
                                    const PowerSpectrumTable& power, const ShotNoise& shot) {
  const double kf = binning.kf();
  const double volume = binning.box * binning.box * binning.box;
  BispectrumTable t;
  for (std::size_t r = 0; r < triangles.size(); ++r) {
    const std::int64_t ntri = geometry.ntri[r];
    if (ntri <= 0) continue;
    const Triangle& tri = triangles[r];
    const double p1 = power.P[static_cast<std::size_t>(tri.i)];
    const double p2 = power.P[static_cast<std::size_t>(tri.j)];
    const double p3 = power.P[static_cast<std::size_t>(tri.l)];
    // docs/conventions.md: Estimators: B_shot = (P_i + P_j + P_l)/n̄ + 1/n̄² with shot-noise-subtracted P's.
    const double b_shot = shot.poisson ? (p1 + p2 + p3) / shot.nbar + 1.0 / (shot.nbar * shot.nbar) : 0.0;
    const double b = volume * volume * mode_sums[r] / static_cast<double>(ntri) - b_shot;
    t.i1.push_back(tri.i);
    t.i2.push_back(tri.j);
    t.i3.push_back(tri.l);
    t.k1.push_back(binning.center(tri.i) * kf);
    t.k2.push_back(binning.center(tri.j) * kf);
    t.k3.push_back(binning.center(tri.l) * kf);
    t.k1_eff.push_back(geometry.k1_eff[r] * kf);
    t.k2_eff.push_back(geometry.k2_eff[r] * kf);
    t.k3_eff.push_back(geometry.k3_eff[r] * kf);
    t.cos12_eff.push_back(geometry.cos12_eff[r]);
    t.ntri.push_back(ntri);
    t.B.push_back(b);
    t.B_shot.push_back(b_shot);
    t.Q.push_back(b / (p1 * p2 + p1 * p3 + p2 * p3));
    t.P1.push_back(p1);
    t.P2.push_back(p2);
    t.P3.push_back(p3);
    // Paper eq. Bvariance with V_f/V_B = V/N_tri in our normalisation (docs/conventions.md: Estimators).
    const double ps = shot.poisson ? shot.p_shot : 0.0;
    t.var_gauss.push_back(symmetry_factor(tri) * volume * (p1 + ps) * (p2 + ps) * (p3 + ps) /
                          static_cast<double>(ntri));
  }
  return t;
}

}  // namespace bispec
