#include "bispec/estimate/bispectrum.hpp"

#include <algorithm>
#include <cmath>

#include "bispec/shells/shell_fields.hpp"
#include "bispec/triangles/shell_groups.hpp"

namespace bispec {

namespace {
template <class T>
std::vector<std::vector<double>> mode_sums_in(const std::vector<LegTriple>& products, const SlabLayout& layout,
                                              const Binning& binning, const ShellModes& shells,
                                              const std::vector<Triangle>& triangles, int group_size, MPI_Comm comm,
                                              BispectrumWork* work, const FftPlanning& planning) {
  const double plan_start = MPI_Wtime();
  const PrunedShellFft<T> fft(layout, comm, shells.band, planning, shell_chunk_rows(layout));
  const double plan_seconds = MPI_Wtime() - plan_start;
  ShellFieldCache<T> cache(layout, fft, shells);
  const int nb = binning.n_bispec;
  const std::vector<GroupPass> passes = group_passes(triangles, nb, group_size > 0 ? group_size : nb);
  KernelWork kernel;
  // In one pass the products are summed family by family (weight_families): the multipoles' L_2
  // fields, then their L_4 fields, beside the unweighted ones, not all at once (a third less memory
  // for B0, B2, B4, and so less fresh memory to fault in). With shell groups every family would
  // build the unweighted fields again, so there all products are summed together.
  std::vector<std::vector<std::size_t>> families = weight_families(products);
  if (passes.size() > 1) {
    families.assign(1, std::vector<std::size_t>(products.size()));
    for (std::size_t p = 0; p < products.size(); ++p) families.front()[p] = p;
  }
  std::vector<std::vector<double>> sums(products.size());
  for (const std::vector<std::size_t>& family : families) {
    std::vector<LegTriple> these;
    for (const std::size_t p : family) these.push_back(products[p]);
    std::vector<std::vector<double>> family_sums = grouped_triangle_sums(cache, passes, triangles, nb, these, &kernel);
    for (std::size_t k = 0; k < family.size(); ++k) sums[family[k]] = std::move(family_sums[k]);
  }
  if (work) {
    const auto& timing = fft.timing();
    *work = {plan_seconds,     cache.build_seconds(), kernel.seconds,    kernel.flops,
             timing.transform_seconds, timing.fftw_seconds, timing.transforms};
  }
  const double n3 = std::pow(static_cast<double>(layout.n), 3);
  for (std::vector<double>& s : sums) {
    MPI_Allreduce(MPI_IN_PLACE, s.data(), static_cast<int>(s.size()), MPI_DOUBLE, MPI_SUM, comm);
    for (double& v : s) v /= n3;
  }
  return sums;
}
}  // namespace

std::vector<std::vector<double>> bispectrum_mode_sums(const std::vector<LegTriple>& products, const SlabLayout& layout,
                                                      const Binning& binning, const ShellModes& shells,
                                                      const std::vector<Triangle>& triangles, Precision precision,
                                                      MPI_Comm comm, int group_size, BispectrumWork* work,
                                                      const FftPlanning& planning) {
  if (precision == Precision::Double)
    return mode_sums_in<double>(products, layout, binning, shells, triangles, group_size, comm, work, planning);
  return mode_sums_in<float>(products, layout, binning, shells, triangles, group_size, comm, work, planning);
}

std::vector<double> bispectrum_mode_sums(const SlabField<double>& delta, const Binning& binning,
                                         const ShellModes& shells, const std::vector<Triangle>& triangles,
                                         Precision precision, MPI_Comm comm, int group_size,
                                         BispectrumWork* work, const FftPlanning& planning) {
  const Leg leg{&delta, ModeWeight()};
  return bispectrum_mode_sums({{leg, leg, leg}}, delta.layout(), binning, shells, triangles, precision, comm,
                              group_size, work, planning)
      .front();
}

double InputSpectra::pair_shot(int x, int y) const {
  const ShotNoise& a = shot[static_cast<std::size_t>(x)];
  const ShotNoise& b = shot[static_cast<std::size_t>(y)];
  return tracer[static_cast<std::size_t>(x)] == tracer[static_cast<std::size_t>(y)] && a.poisson && b.poisson
             ? a.p_shot
             : 0.0;
}

std::vector<std::array<int, 3>> pairings_within_shells(const std::array<int, 3>& bins) {
  std::vector<std::array<int, 3>> out;
  std::array<int, 3> sigma = {0, 1, 2};
  do {
    if (bins[0] == bins[static_cast<std::size_t>(sigma[0])] && bins[1] == bins[static_cast<std::size_t>(sigma[1])] &&
        bins[2] == bins[static_cast<std::size_t>(sigma[2])])
      out.push_back(sigma);
  } while (std::next_permutation(sigma.begin(), sigma.end()));
  return out;
}

BispectrumTable assemble_bispectrum(const std::vector<Triangle>& triangles, const Binning& binning,
                                    const TriangleGeometry& geometry, const std::vector<double>& mode_sums,
                                    const InputSpectra& inputs, const std::array<int, 3>& legs) {
  const double kf = binning.kf();
  const double volume = binning.box * binning.box * binning.box;
  // P_{X_a X_b} at bin `bin`, for legs a and b.
  const auto power = [&](int a, int b, int bin) {
    return inputs.power[static_cast<std::size_t>(legs[static_cast<std::size_t>(a)])]
                       [static_cast<std::size_t>(legs[static_cast<std::size_t>(b)])]
                           .P[static_cast<std::size_t>(bin)];
  };
  const auto pair_shot = [&](int a, int b) {
    return inputs.pair_shot(legs[static_cast<std::size_t>(a)], legs[static_cast<std::size_t>(b)]);
  };
  // docs/conventions.md: Estimators: the 1/n̄² term needs all three legs on one Poisson tracer.
  const ShotNoise& first = inputs.shot[static_cast<std::size_t>(legs[0])];
  const double triple_shot = pair_shot(0, 1) > 0 && pair_shot(0, 2) > 0 ? first.b_shot_constant : 0.0;
  BispectrumTable t;
  for (std::size_t r = 0; r < triangles.size(); ++r) {
    const std::int64_t ntri = geometry.ntri[r];
    if (ntri <= 0) continue;
    const Triangle& tri = triangles[r];
    const std::array<int, 3> bins = {tri.i, tri.j, tri.l};
    const double p1 = power(0, 0, tri.i), p2 = power(1, 1, tri.j), p3 = power(2, 2, tri.l);
    // docs/conventions.md: Estimators: a term P_{X_a X_c}(k_c) P_shot for every two legs a, b on one
    // tracer (the same object at both), with shot-noise-subtracted P's; for one input of weights w
    // B_shot = V Σw²/(Σw)² (P_i + P_j + P_l) + V² Σw³/(Σw)³ ((P_i + P_j + P_l)/n̄ + 1/n̄² for equal
    // weights).
    double b_shot = triple_shot;
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const double shared = pair_shot(a, b);
      if (shared > 0) b_shot += shared * power(a, c, bins[static_cast<std::size_t>(c)]);
    }
    const double b = volume * volume * mode_sums[r] / static_cast<double>(ntri) - b_shot;
    // Paper eq. 29 with V_f/V_B = V/N_tri in our normalisation, and its form for three fields
    // (docs/conventions.md: Estimators): a product of total (signal + noise) powers
    // P_{X_a X_σ(a)} for every permutation σ of the legs that maps each leg to one of the same bin
    // (6, 2, 1 of them: s_B P^3 for one input).
    double pairings = 0;
    for (const std::array<int, 3>& sigma : pairings_within_shells(bins)) {
      double product = 1;
      for (int a = 0; a < 3; ++a) {
        const int s = sigma[static_cast<std::size_t>(a)];
        product *= power(a, s, bins[static_cast<std::size_t>(a)]) + pair_shot(a, s);
      }
      pairings += product;
    }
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
    t.P_k1.push_back(p1);
    t.P_k2.push_back(p2);
    t.P_k3.push_back(p3);
    t.var_gauss.push_back(volume * pairings / static_cast<double>(ntri));
  }
  return t;
}

BispectrumTable assemble_bispectrum(const std::vector<Triangle>& triangles, const Binning& binning,
                                    const TriangleGeometry& geometry, const std::vector<double>& mode_sums,
                                    const PowerSpectrumTable& power, const ShotNoise& shot) {
  return assemble_bispectrum(triangles, binning, geometry, mode_sums, one_input(power, shot), {0, 0, 0});
}

InputSpectra one_input(const PowerSpectrumTable& power, const ShotNoise& shot) {
  InputSpectra one;
  one.power = {{power}};
  one.shot = {shot};
  one.tracer = {0};
  return one;
}

}  // namespace bispec
