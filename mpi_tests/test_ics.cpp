// `bispec ics` fields and particles (docs/conventions.md: Initial conditions and Realization suites) against independent answers: the same seed at every
// rank count, the Gaussian P against M²P_φ, the local-fNL field against its definition, the primordial
// bispectrum of ±fNL pairs against B0 averaged over each bin's fundamental triangles, and
// the LPT displacements of plane waves against their closed forms.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>
#include <string>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/ics/initial_field.hpp"
#include "bispec/ics/lpt.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/shells/shell_fields.hpp"
#include "bispec/triangles/triangle_sums.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

using testing::gather_on_root;
using testing::rank_of;

constexpr double kTwoPi = 6.283185307179586476925;

const LinearPower& default_power() {
  static const LinearPower power(CosmologyParams{});
  return power;
}

// The displaced lattice of one member at z on `comm`, gathered on rank 0 in lattice order.
struct GatheredLattice {
  std::vector<double> pos, vel;
};
GatheredLattice lattice_on(MPI_Comm comm, int np, double fnl, int lpt, double z) {
  const MemberField member =
      make_member_field(np, 1600.0, 42, fnl, PrimordialTemplate::local, lpt, default_power(), comm);
  const LatticeParticles p = displace_lattice(member.displacement, 1600.0, lpt_growth(CosmologyParams{}, z, 0.0));
  return {gather_on_root(p.pos, comm), gather_on_root(std::vector<double>(p.vel.begin(), p.vel.end()), comm)};
}

TEST(Ics, SameSeedGivesTheSameParticlesAtAnyRankCount) {
  const GatheredLattice here = lattice_on(MPI_COMM_WORLD, 24, 100.0, 2, 0.0);
  if (rank_of(MPI_COMM_WORLD) != 0) return;
  const GatheredLattice alone = lattice_on(MPI_COMM_SELF, 24, 100.0, 2, 0.0);
  ASSERT_EQ(here.pos.size(), alone.pos.size());
  double worst_pos = 0, worst_vel = 0, vel_scale = 0;
  for (std::size_t i = 0; i < here.pos.size(); ++i) {
    double d = std::abs(here.pos[i] - alone.pos[i]);
    d = std::min(d, 1600.0 - d);  // periodic
    worst_pos = std::max(worst_pos, d);
    worst_vel = std::max(worst_vel, std::abs(here.vel[i] - alone.vel[i]));
    vel_scale = std::max(vel_scale, std::abs(alone.vel[i]));
  }
  EXPECT_LT(worst_pos, 1e-8);  // Mpc/h; only FFT round-off differs between decompositions
  EXPECT_LE(worst_vel, 1e-6 * vel_scale);
  EXPECT_GT(vel_scale, 10.0);  // km/s: the particles did move
}

// The white noise drawn in Fourier space (docs/conventions.md: Initial conditions, "Phases") is
// Hermitian: a real-space round trip (c2r, then r2c) gives it back; a non-Hermitian kz = 0 or Nyquist
// plane, or a complex self-conjugate mode, would not survive it. Its modes have ⟨|w_k|²⟩ N³ = 1, and
// the real-space field is unit white noise.
TEST(Ics, WhiteNoiseModesAreHermitianWithTheVarianceOfRealUnitNoise) {
  const int n = 24;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  const SlabField<double> w = white_noise_modes(layout, 9);
  SlabField<double> round_trip = real_space_copy(w, MPI_COMM_WORLD);
  double sums[4] = {0, 0, 0, 0};  // Σ|w|² N³, modes, Σ w(x)², cells
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        sums[2] += std::pow(round_trip.real()[layout.real_index(x, y, z)], 2);
        sums[3] += 1;
      }
  forward_transform_normalised(round_trip, MPI_COMM_WORLD);
  double worst = 0;
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t kz = 0; kz <= n / 2; ++kz) {
        const std::size_t at = layout.complex_index(x, y, kz);
        worst = std::max(worst, std::abs(round_trip.modes()[at] - w.modes()[at]));
        if (kz > 0 && kz < n / 2) {  // modes with a distinct, unstored partner: each counted once
          sums[0] += std::norm(w.modes()[at]) * n * n * n;
          sums[1] += 1;
        }
      }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_LT(worst, 1e-14);  // |w_k| ~ N^{-3/2} ~ 0.01
  EXPECT_NEAR(sums[0] / sums[1], 1.0, 5.0 / std::sqrt(sums[1]));
  EXPECT_NEAR(sums[2] / sums[3], 1.0, 5.0 * std::sqrt(2.0 / sums[3]));
}

// The modes of a field with |n_i| <= m_max, in a dense cube on rank 0 (zero elsewhere): index
// ((nx + m) (2m + 1) + ny + m) (m + 1) + nz for nz in [0, m].
std::vector<std::complex<double>> low_modes_on_root(const SlabField<double>& field, int m) {
  const SlabLayout& l = field.layout();
  const int side = 2 * m + 1;
  std::vector<double> dense(static_cast<std::size_t>(2 * side * side * (m + 1)), 0.0);
  for (std::ptrdiff_t x = 0; x < l.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < l.n; ++y)
      for (std::ptrdiff_t kz = 0; kz <= m; ++kz) {
        const std::ptrdiff_t nx = signed_mode(l.local_0_start + x, l.n), ny = signed_mode(y, l.n);
        if (std::abs(nx) > m || std::abs(ny) > m) continue;
        const auto at = static_cast<std::size_t>(((nx + m) * side + ny + m) * (m + 1) + kz);
        const std::complex<double> v = field.modes()[l.complex_index(x, y, kz)];
        dense[2 * at] = v.real();
        dense[2 * at + 1] = v.imag();
      }
  MPI_Allreduce(MPI_IN_PLACE, dense.data(), static_cast<int>(dense.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  std::vector<std::complex<double>> out(dense.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {dense[2 * i], dense[2 * i + 1]};
  return out;
}

// r = Re Σ a b* / √(Σ|a|² Σ|b|²) over the modes of each shell s k_f <= |k| < (s + 1) k_f, s < m_max,
// and (last entry) over all of |k| < m_max k_f; the kz = 0 plane counts once per stored mode.
std::vector<double> shell_correlations(const std::vector<std::complex<double>>& a,
                                       const std::vector<std::complex<double>>& b, int m) {
  const int side = 2 * m + 1;
  std::vector<std::array<double, 3>> sums(static_cast<std::size_t>(m + 1), {0.0, 0.0, 0.0});
  for (int nx = -m; nx <= m; ++nx)
    for (int ny = -m; ny <= m; ++ny)
      for (int nz = 0; nz <= m; ++nz) {
        const double k = std::sqrt(static_cast<double>(nx * nx + ny * ny + nz * nz));
        if (k == 0 || k >= m) continue;
        const auto at = static_cast<std::size_t>(((nx + m) * side + ny + m) * (m + 1) + nz);
        for (const std::size_t s : {static_cast<std::size_t>(k), static_cast<std::size_t>(m)}) {
          sums[s][0] += (a[at] * std::conj(b[at])).real();
          sums[s][1] += std::norm(a[at]);
          sums[s][2] += std::norm(b[at]);
        }
      }
  std::vector<double> r;
  for (std::size_t s = 1; s < sums.size(); ++s) r.push_back(sums[s][0] / std::sqrt(sums[s][1] * sums[s][2]));
  return r;
}

// One seed's ICs at 32³ and 64³ particles (docs/conventions.md: Initial conditions, "Phases"): their
// linear δ_L(k) (fNL term included) and the δ of their particles at z = 99, measured on one 32³
// mesh, correlate to r >= 0.999 in every shell below half the coarse lattice's Nyquist frequency.
// Fields drawn in real space cell by cell correlate at r ~ 0 ± 0.1 here.
TEST(Ics, OneSeedGivesTheSameLowModesAtAnyParticleCount) {
  const double box = 1600.0, fnl = 100.0, z = 99.0;
  const int coarse = 32, fine = 64, m = coarse / 4;  // k < k_Ny(coarse)/2 = (coarse/4) k_f
  const MemberField a =
      make_member_field(coarse, box, 42, fnl, PrimordialTemplate::local, 2, default_power(), MPI_COMM_WORLD);
  const MemberField b =
      make_member_field(fine, box, 42, fnl, PrimordialTemplate::local, 2, default_power(), MPI_COMM_WORLD);
  const std::vector<double> r_linear =
      shell_correlations(low_modes_on_root(*a.delta0, m), low_modes_on_root(*b.delta0, m), m);

  MeasureParams params;
  params.ngrid = coarse;
  params.interlace = true;
  params.cache_dir = "none";
  params.quiet = true;
  const SlabLayout mesh = make_slab_layout(coarse, MPI_COMM_WORLD);
  std::vector<std::vector<std::complex<double>>> particle_modes;
  for (const MemberField* member : {&a, &b}) {
    const LatticeParticles p = displace_lattice(member->displacement, box, lpt_growth(CosmologyParams{}, z, 0.0));
    ParticleSet set;
    set.pos = p.pos;
    particle_modes.push_back(low_modes_on_root(
        density_modes_from_particles(std::move(set), mesh, box, params, Log(MPI_COMM_WORLD, true), MPI_COMM_WORLD), m));
  }
  const std::vector<double> r_particles = shell_correlations(particle_modes[0], particle_modes[1], m);
  if (rank_of(MPI_COMM_WORLD) != 0) return;
  for (std::size_t s = 0; s < r_linear.size(); ++s) {
    const std::string where = s + 1 < r_linear.size() ? "shell " + std::to_string(s + 1) + " k_f" : "all k < k_Ny/2";
    std::printf("[ics] 32^3 vs 64^3, %s: r(delta_L) = %.7f, r(particles, z = 99) = %.7f\n", where.c_str(),
                r_linear[s], r_particles[s]);
    EXPECT_GE(r_linear[s], 0.999) << where;
    EXPECT_GE(r_particles[s], 0.999) << where;
  }
}

TEST(Ics, FnlFieldIsPhiPlusFnlTimesPhiSquaredMinusMean) {
  const SlabLayout layout = make_slab_layout(16, MPI_COMM_WORLD);
  SlabField<double> gauss = primordial_potential_modes(layout, 1600.0, 5, 0.0, PrimordialTemplate::local,
                                                       default_power(), MPI_COMM_WORLD);
  SlabField<double> png = primordial_potential_modes(layout, 1600.0, 5, 300.0, PrimordialTemplate::local,
                                                     default_power(), MPI_COMM_WORLD);
  const SlabField<double> phi = real_space_copy(gauss, MPI_COMM_WORLD);
  const SlabField<double> Phi = real_space_copy(png, MPI_COMM_WORLD);
  double local[3] = {0, 0, 0};  // Σφ², Σ|Φ − φ − f(φ² − ⟨φ²⟩)| later
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < 16; ++y)
      for (std::ptrdiff_t z = 0; z < 16; ++z) local[0] += std::pow(phi.real()[layout.real_index(x, y, z)], 2);
  MPI_Allreduce(MPI_IN_PLACE, local, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double mean_sq = local[0] / 4096.0;
  double worst = 0;
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < 16; ++y)
      for (std::ptrdiff_t z = 0; z < 16; ++z) {
        const std::size_t at = layout.real_index(x, y, z);
        const double f = phi.real()[at];
        worst = std::max(worst, std::abs(Phi.real()[at] - f - 300.0 * (f * f - mean_sq)));
      }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_LT(worst, 1e-12 * std::sqrt(mean_sq));
  EXPECT_GT(mean_sq, 1e-12);  // φ ~ 1e-5
}

TEST(Ics, GaussianLinearPowerMatchesPoissonFactorSquaredTimesPphi) {
  // Every mode's |δ_k|² V / (M² P_φ) has mean 1 and variance 1 for a Gaussian field (docs/conventions.md: Initial conditions), so
  // their mean over the ~N³/2 independent modes is 1 within ~1/sqrt(N³/2).
  const int n = 48;
  const double box = 1600.0, volume = box * box * box;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  SlabField<double> delta = primordial_potential_modes(layout, box, 11, 0.0, PrimordialTemplate::local,
                                                       default_power(), MPI_COMM_WORLD);
  apply_poisson_factor(delta, box, default_power(), 0.5);
  double sums[2] = {0, 0};
  const double kf = kTwoPi / box;
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t kz = 1; kz < n / 2; ++kz) {  // planes with a distinct partner only
        const double nx = static_cast<double>(signed_mode(layout.local_0_start + x, n));
        const double ny = static_cast<double>(signed_mode(y, n));
        const double k = kf * std::sqrt(nx * nx + ny * ny + static_cast<double>(kz * kz));
        const double expected = default_power().linear(k, 0.5) / volume;
        sums[0] += std::norm(delta.modes()[layout.complex_index(x, y, kz)]) / expected;
        sums[1] += 1;
      }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(sums[0] / sums[1], 1.0, 4.0 / std::sqrt(sums[1]));

  // And bin by bin with the estimator, χ² against M²P_φ averaged over the bin's modes' k_eff.
  const Binning binning = make_binning(n, box, 3, 0, 0, false);
  const PowerSpectrumTable p = measure_power_spectrum(delta, binning, 0.0, MPI_COMM_WORLD);
  double chi2 = 0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    const double theory = default_power().linear(p.k_eff[b], 0.5);
    const double sigma = theory * std::sqrt(2.0 / static_cast<double>(p.n_modes[b]));
    chi2 += std::pow((p.P[b] - theory) / sigma, 2);
  }
  const double dof = static_cast<double>(p.size());
  EXPECT_LT(chi2 / dof, 1.0 + 5 * std::sqrt(2.0 / dof));
}

// Σ over each bin's fundamental triangles of B0(q1,q2,q3) / N_tri, with B0 = 2 fNL [A1 A2 C3 + A1 C2 A3 +
// C1 A2 A3], A = M P_φ and C = M (docs/conventions.md: Initial conditions): products of weighted shell fields, as the estimator does.
std::vector<double> bin_averaged_b0(const SlabLayout& layout, const Binning& binning, const ShellModes& shells,
                                    const std::vector<Triangle>& triangles, const TriangleGeometry& geometry,
                                    double fnl, double z) {
  const double kf = kTwoPi / binning.box;
  SlabField<double> weight_a(layout), weight_c(layout);
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < layout.n; ++y)
      for (std::ptrdiff_t kz = 0; kz < layout.nz_complex(); ++kz) {
        const double nx = static_cast<double>(signed_mode(layout.local_0_start + x, layout.n));
        const double ny = static_cast<double>(signed_mode(y, layout.n));
        const double k = kf * std::sqrt(nx * nx + ny * ny + static_cast<double>(kz * kz));
        const std::size_t at = layout.complex_index(x, y, kz);
        const double m = k > 0 ? default_power().poisson_factor(k, z) : 0.0;
        weight_c.modes()[at] = m;
        weight_a.modes()[at] = k > 0 ? m * default_power().primordial_power(k) : 0.0;
      }
  const PrunedShellFft<double> fft(layout, MPI_COMM_WORLD, shells.band);
  std::vector<SlabField<double>> a, c;
  for (int b = 0; b < binning.n_bispec; ++b) {
    a.emplace_back(layout);
    make_shell_field(a.back(), fft, shells, b, Leg{&weight_a, ModeWeight()});
    c.emplace_back(layout);
    make_shell_field(c.back(), fft, shells, b, Leg{&weight_c, ModeWeight()});
  }
  std::vector<const double*> pa, pc;
  for (int b = 0; b < binning.n_bispec; ++b) pa.push_back(a[b].real()), pc.push_back(c[b].real());
  const std::size_t length = static_cast<std::size_t>(layout.local_n0 * layout.n * layout.nz_padded());
  std::vector<double> sum = triangle_sums(pa, pa, pc, length, triangles);
  const std::vector<double> s2 = triangle_sums(pa, pc, pa, length, triangles);
  const std::vector<double> s3 = triangle_sums(pc, pa, pa, length, triangles);
  for (std::size_t t = 0; t < sum.size(); ++t) sum[t] += s2[t] + s3[t];
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), static_cast<int>(sum.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double n3 = std::pow(static_cast<double>(layout.n), 3);
  std::vector<double> b0(sum.size());
  // A C A ~ M³ P_φ² is in (Mpc/h)^6 already: the weights carry no volume factor.
  for (std::size_t t = 0; t < sum.size(); ++t)
    b0[t] = 2.0 * fnl * sum[t] / (n3 * static_cast<double>(geometry.ntri[t]));
  return b0;
}

TEST(Ics, PairedFnlFieldsGiveTheBinAveragedPrimordialBispectrum) {
  // for 8 paired seeds of 64³ linear fields, the mean of (B(+f) − B(−f))/2 matches B0 averaged
  // over each bin's triangles with χ²/dof ≈ 1. The Gaussian part cancels exactly in the difference.
  const int n = 64, realizations = 8;
  const double box = 1600.0, fnl = 100.0, z = 0.0, volume = box * box * box;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  const Binning binning = make_binning(n, box, 3, 0, 0, false);
  const std::vector<Triangle> triangles = make_triangles(binning, false);
  const ShellModes shells = collect_shell_modes(layout, binning);
  const TriangleGeometry geometry = compute_triangle_geometry(layout, binning, shells, triangles, MPI_COMM_WORLD);
  const std::vector<double> expected = bin_averaged_b0(layout, binning, shells, triangles, geometry, fnl, z);

  std::vector<std::vector<double>> half_diff;  // per realization, per triangle
  for (int r = 0; r < realizations; ++r) {
    std::vector<double> b[2];
    for (int s = 0; s < 2; ++s) {
      SlabField<double> delta =
          primordial_potential_modes(layout, box, 1000 + static_cast<std::uint64_t>(r), s == 0 ? fnl : -fnl,
                                     PrimordialTemplate::local, default_power(), MPI_COMM_WORLD);
      apply_poisson_factor(delta, box, default_power(), z);
      b[s] = bispectrum_mode_sums(delta, binning, shells, triangles, Precision::Double, MPI_COMM_WORLD);
    }
    std::vector<double> d(triangles.size());
    for (std::size_t t = 0; t < d.size(); ++t)
      d[t] = volume * volume * (b[0][t] - b[1][t]) / (2.0 * static_cast<double>(geometry.ntri[t]));
    half_diff.push_back(d);
  }
  double chi2 = 0;
  int used = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (geometry.ntri[t] == 0) continue;
    double mean = 0, var = 0;
    for (const auto& d : half_diff) mean += d[t] / realizations;
    for (const auto& d : half_diff) var += std::pow(d[t] - mean, 2) / (realizations - 1);
    chi2 += std::pow(mean - expected[t], 2) / (var / realizations);
    ++used;
  }
  ASSERT_GT(used, 30);
  // Bins share shells, so the χ² terms are correlated: the limits are wide, but a wrong sign, factor
  // or missing permutation of B0 gives χ²/dof in the hundreds.
  EXPECT_GT(chi2 / used, 0.3);
  EXPECT_LT(chi2 / used, 2.5);
  if (rank_of(MPI_COMM_WORLD) == 0) std::printf("[ics] chi2/dof = %.3f over %d triangle bins\n", chi2 / used, used);
}

// δ = A cos(k1 x) + B cos(k2 y) on the lattice: ψ1 = (−(A/k1) sin k1x, −(B/k2) sin k2y, 0) and
// ψ2 = (AB/(k1²+k2²)) (k1 sin k1x cos k2y, k2 cos k1x sin k2y, 0) (2LPT, see ics/lpt.hpp).
TEST(Ics, LptDisplacementsOfTwoPlaneWavesMatchTheirClosedForms) {
  const int n = 16;
  const double box = 100.0, A = 0.3, B = 0.2;
  const double k1 = kTwoPi / box * 2, k2 = kTwoPi / box * 3;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  SlabField<double> delta(layout);
  delta.fill_zero();
  const double h = box / n;
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        const double px = static_cast<double>(layout.local_0_start + x) * h, py = static_cast<double>(y) * h;
        delta.real()[layout.real_index(x, y, z)] = A * std::cos(k1 * px) + B * std::cos(k2 * py);
      }
  forward_transform_normalised(delta, MPI_COMM_WORLD);
  const LptDisplacement lpt = lpt_displacement(delta, box, 2, MPI_COMM_WORLD);
  double worst = 0;
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        const std::size_t at = layout.real_index(x, y, z);
        const double px = static_cast<double>(layout.local_0_start + x) * h, py = static_cast<double>(y) * h;
        const double c2 = A * B / (k1 * k1 + k2 * k2);
        const double want1[3] = {-A / k1 * std::sin(k1 * px), -B / k2 * std::sin(k2 * py), 0};
        const double want2[3] = {c2 * k1 * std::sin(k1 * px) * std::cos(k2 * py),
                                 c2 * k2 * std::cos(k1 * px) * std::sin(k2 * py), 0};
        for (int d = 0; d < 3; ++d) {
          worst = std::max(worst, std::abs(lpt.psi1[d].real()[at] - want1[d]));
          worst = std::max(worst, std::abs(lpt.psi2[d].real()[at] - want2[d]));
        }
      }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_LT(worst, 1e-12);
}

// a snapshot's low-k P follows the P of its own linear field. The same modes are compared,
// so cosmic variance cancels: at z = 99 (displacements of 0.1 Mpc/h) only the lattice's response to
// CIC assignment remains (< 1%); at z = 1 LPT's damping of the propagator (exp(−k²σ_v²/2)) and mode
// coupling add a few per cent.
TEST(Ics, SnapshotPowerFollowsItsOwnLinearField) {
  const int np = 48;
  const double box = 1200.0;
  const MemberField member =
      make_member_field(np, box, 77, 100.0, PrimordialTemplate::local, 2, default_power(), MPI_COMM_WORLD);
  const Binning binning = make_binning(np, box, 3, 0, 0, false);
  const Background& background = default_power().background();
  for (const auto& [z, tolerance] : {std::pair<double, double>{99.0, 0.01}, {1.0, 0.06}}) {
    const LatticeParticles particles =
        displace_lattice(member.displacement, box, lpt_growth(CosmologyParams{}, z, 0.0));
    MeasureParams params;
    params.ngrid = np;
    params.interlace = true;
    params.cache_dir = "none";
    params.quiet = true;
    const Measurement m = measure_particles(
        lattice_input(particles.pos, particles.n_total, box, z, 100.0, PrimordialTemplate::local, 77, "test"),
        params, MPI_COMM_WORLD);
    EXPECT_EQ(m.shot_noise, 0.0);  // lattice ICs: no Poisson shot noise (docs/conventions.md: Estimators)

    SlabField<double> linear(member.layout);
    const double growth = background.growth_factor(z) / background.growth_factor(0.0);
    for (std::size_t i = 0; i < linear.size(); ++i) linear.real()[i] = growth * member.delta0->real()[i];
    const PowerSpectrumTable p = measure_power_spectrum(linear, binning, 0.0, MPI_COMM_WORLD);
    ASSERT_EQ(p.size(), m.power().size());
    for (std::size_t b = 0; b < 4; ++b)
      EXPECT_NEAR(m.power().P[b] / p.P[b], 1.0, tolerance) << "z = " << z << ", k = " << p.k_eff[b];

    // P alone would not see a displacement of the wrong sign (δ → −δ): the snapshot's modes must
    // also correlate with the linear field's, r = Re Σ δ_s δ_L* / √(Σ|δ_s|² Σ|δ_L|²) over k < k_Ny/2.
    const SlabField<double> snapshot = density_modes_from_particles(
        lattice_input(particles.pos, particles.n_total, box, z, 100.0, PrimordialTemplate::local, 77, "test")
            .particles,
        member.layout, box, params, Log(MPI_COMM_WORLD, true), MPI_COMM_WORLD);
    double sums[3] = {0, 0, 0};
    const SlabLayout& l = member.layout;
    for (std::ptrdiff_t x = 0; x < l.local_n0; ++x)
      for (std::ptrdiff_t y = 0; y < np; ++y)
        for (std::ptrdiff_t kz = 0; kz < l.nz_complex(); ++kz) {
          const std::ptrdiff_t nx = signed_mode(l.local_0_start + x, np), ny = signed_mode(y, np);
          if (4 * (nx * nx + ny * ny + kz * kz) >= np * np / 4) continue;
          const std::size_t at = l.complex_index(x, y, kz);
          const std::complex<double> a = snapshot.modes()[at], b = linear.modes()[at];
          sums[0] += (a * std::conj(b)).real();
          sums[1] += std::norm(a);
          sums[2] += std::norm(b);
        }
    MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_GT(sums[0] / std::sqrt(sums[1] * sums[2]), z > 10 ? 0.99 : 0.95) << "z = " << z;
  }
}

TEST(Ics, GrowthFactorsFollowTheBackground) {
  const CosmologyParams cosmology;
  const LptGrowth today = lpt_growth(cosmology, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(today.D1, 1.0);
  const double omega_m0 = cosmology.omega_m;
  EXPECT_NEAR(today.D2, -3.0 / 7.0 * std::pow(omega_m0, -1.0 / 143.0), 1e-12);
  EXPECT_NEAR(today.f2, 2 * std::pow(omega_m0, 6.0 / 11.0), 1e-12);
  EXPECT_NEAR(today.hubble, 100.0, 1e-12);
  // Deep in matter domination D ∝ a and f → 1.
  const LptGrowth early = lpt_growth(cosmology, 99.0, 0.0);
  const Background background(cosmology);
  EXPECT_NEAR(early.D1, background.growth_factor(99.0) / background.growth_factor(0.0), 1e-12);
  EXPECT_NEAR(early.f1, 1.0, 2e-4);
  EXPECT_NEAR(early.D1 * 100.0 * background.growth_factor(0.0), 1.0, 1e-3);
}

}  // namespace
}  // namespace bispec
