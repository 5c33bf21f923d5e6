#include "bispec/estimate/triangle_geometry.hpp"

#include <fftw3.h>

#include <cmath>

#include "bispec/core/error.hpp"
#include "bispec/shells/shell_fields.hpp"
#include "bispec/triangles/triangle_sums.hpp"

namespace bispec {

namespace {
using Fields = std::vector<SlabField<double>>;

Fields make_fields(const SlabLayout& layout, const SlabFft<double>& fft, const ShellModes& shells, int n_bins,
                   ShellWeight weight) {
  Fields fields;
  fields.reserve(static_cast<std::size_t>(n_bins));
  for (int b = 0; b < n_bins; ++b) {
    fields.emplace_back(layout);
    make_shell_field(fields.back(), fft, shells, b, weight, nullptr);
  }
  return fields;
}

std::vector<const double*> pointers(const Fields& fields) {
  std::vector<const double*> p;
  for (const auto& f : fields) p.push_back(f.real());
  return p;
}

void reduce(std::vector<double>& v, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_SUM, comm);
}
}  // namespace

TriangleGeometry compute_triangle_geometry(const SlabLayout& layout, const Binning& binning,
                                           const ShellModes& shells, const std::vector<Triangle>& triangles,
                                           MPI_Comm comm) {
  const int nb = binning.n_bispec;
  SlabField<double> plan_buffer(layout);
  const SlabFft<double> fft(plan_buffer, comm, FFTW_ESTIMATE);
  const std::size_t length = static_cast<std::size_t>(layout.local_n0 * layout.n * layout.nz_padded());
  const double n3 = std::pow(static_cast<double>(layout.n), 3);

  // Pass 1: I = Σ e^{ikx}, W = Σ |n| e^{ikx}, R = Σ |n|^{-1} e^{ikx} per bin.
  std::vector<double> count, q1, q2, q3, q1_over_q2, q2_over_q1, q3sq_over_q1q2;
  {
    Fields unit = make_fields(layout, fft, shells, nb, ShellWeight::Unit);
    Fields knorm = make_fields(layout, fft, shells, nb, ShellWeight::K);
    Fields inverse = make_fields(layout, fft, shells, nb, ShellWeight::InverseK);
    const auto I = pointers(unit), W = pointers(knorm), R = pointers(inverse);
    count = triangle_sums(I, I, I, length, triangles);
    q1 = triangle_sums(W, I, I, length, triangles);
    q2 = triangle_sums(I, W, I, length, triangles);
    q3 = triangle_sums(I, I, W, length, triangles);
    q1_over_q2 = triangle_sums(W, R, I, length, triangles);
    q2_over_q1 = triangle_sums(R, W, I, length, triangles);
    // Pass 2 needs only R and S = Σ |n|^2 e^{ikx}: free I and W first.
    unit.clear();
    knorm.clear();
    Fields ksq = make_fields(layout, fft, shells, nb, ShellWeight::KSquared);
    q3sq_over_q1q2 = triangle_sums(R, R, pointers(ksq), length, triangles);
  }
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
    // cos θ12 = (q3² − q1² − q2²) / (2 q1 q2) on each fundamental triangle (SPEC §4).
    g.cos12_eff.push_back(0.5 * (q3sq_over_q1q2[t] - q1_over_q2[t] - q2_over_q1[t]) * norm);
  }
  return g;
}

}  // namespace bispec
