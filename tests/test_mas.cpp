// Mass-assignment kernels, windows, deposit, deconvolution and interlacing on one rank, checked
// against closed forms: the B-spline formula, the Poisson-summed (aliased) window, the CIC footprint of
// a particle at a cell centre.
#include <fftw3.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "bispec/assign/interlace.hpp"
#include "bispec/assign/mas_kernel.hpp"
#include "bispec/assign/mass_assignment.hpp"
#include "bispec/assign/window.hpp"
#include "bispec/core/error.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/grid/slab_layout.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.14159265358979323846;
const MassAssignment kSchemes[] = {MassAssignment::NGP, MassAssignment::CIC, MassAssignment::TSC,
                                   MassAssignment::PCS};

// The centred B-spline of order p >= 2 from its truncated-power form,
// M_p(s) = 1/(p-1)! Σ_k (-1)^k C(p,k) (s + p/2 - k)_+^{p-1}: independent of the kernel's piecewise code.
double bspline(int p, double s) {
  double sum = 0, binom = 1, factorial = 1;
  for (int k = 1; k < p; ++k) factorial *= k;
  for (int k = 0; k <= p; ++k) {
    const double arg = s + 0.5 * p - k;
    if (arg > 0) sum += (k % 2 ? -1 : 1) * binom * std::pow(arg, p - 1);
    binom = binom * (p - k) / (k + 1);
  }
  return sum / factorial;
}

struct Mesh {
  SlabLayout layout;
  std::vector<int> owners;
  explicit Mesh(std::ptrdiff_t n)
      : layout(make_slab_layout(n, MPI_COMM_SELF)), owners(plane_owners(layout, MPI_COMM_SELF)) {}
};

double mesh_sum(const SlabField<double>& field) {
  const SlabLayout& l = field.layout();
  double sum = 0;
  for (std::ptrdiff_t x = 0; x < l.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < l.n; ++y)
      for (std::ptrdiff_t z = 0; z < l.n; ++z) sum += field.real()[l.real_index(x, y, z)];
  return sum;
}

TEST(MasKernel, WeightsSumToOneAndAreNonNegative) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-3.0, 40.0);
  for (MassAssignment mas : kSchemes) {
    for (int trial = 0; trial < 2000; ++trial) {
      const double u = uniform(rng);
      std::ptrdiff_t first = 0;
      double w[4] = {0, 0, 0, 0};
      const int count = mas_stencil(mas, u, first, w);
      ASSERT_EQ(count, mas_order(mas));
      double sum = 0;
      for (int k = 0; k < count; ++k) {
        EXPECT_GE(w[k], 0.0);
        sum += w[k];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << to_string(mas) << " u=" << u;
    }
  }
}

TEST(MasKernel, WeightsAreTheBSplineAtEveryNode) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> uniform(0.0, 16.0);
  for (MassAssignment mas : {MassAssignment::CIC, MassAssignment::TSC, MassAssignment::PCS}) {
    const int p = mas_order(mas);
    for (int trial = 0; trial < 500; ++trial) {
      const double u = uniform(rng);
      std::ptrdiff_t first = 0;
      double w[4] = {0, 0, 0, 0};
      mas_stencil(mas, u, first, w);
      // Every node within reach, inside the stencil or not, gets exactly the B-spline weight.
      for (std::ptrdiff_t j = first - 2; j < first + p + 2; ++j) {
        const double expected = bspline(p, static_cast<double>(j) - u);
        const double got = (j >= first && j < first + p) ? w[j - first] : 0.0;
        EXPECT_NEAR(got, expected, 1e-13) << to_string(mas) << " u=" << u << " node " << j;
      }
    }
  }
}

TEST(MasKernel, KnownFootprints) {
  std::ptrdiff_t first = 0;
  double w[4];
  ASSERT_EQ(mas_stencil(MassAssignment::CIC, 2.25, first, w), 2);
  EXPECT_EQ(first, 2);
  EXPECT_DOUBLE_EQ(w[0], 0.75);
  EXPECT_DOUBLE_EQ(w[1], 0.25);

  ASSERT_EQ(mas_stencil(MassAssignment::TSC, 3.0, first, w), 3);
  EXPECT_EQ(first, 2);
  EXPECT_DOUBLE_EQ(w[0], 0.125);
  EXPECT_DOUBLE_EQ(w[1], 0.75);
  EXPECT_DOUBLE_EQ(w[2], 0.125);

  ASSERT_EQ(mas_stencil(MassAssignment::PCS, 5.0, first, w), 4);
  EXPECT_EQ(first, 4);
  EXPECT_NEAR(w[0], 1.0 / 6, 1e-15);
  EXPECT_NEAR(w[1], 4.0 / 6, 1e-15);
  EXPECT_NEAR(w[2], 1.0 / 6, 1e-15);
  EXPECT_NEAR(w[3], 0.0, 1e-15);

  mas_stencil(MassAssignment::NGP, 2.49, first, w);
  EXPECT_EQ(first, 2);
  mas_stencil(MassAssignment::NGP, 2.5, first, w);  // a tie goes up
  EXPECT_EQ(first, 3);
  EXPECT_EQ(w[0], 1.0);
}

TEST(MasKernel, GridCoordinateWrapsPeriodically) {
  std::ptrdiff_t base = -1;
  double t = -1;
  ASSERT_TRUE(split_grid_coordinate(7.75, 8, base, t));
  EXPECT_EQ(base, 7);
  EXPECT_DOUBLE_EQ(t, 0.75);
  ASSERT_TRUE(split_grid_coordinate(8.0, 8, base, t));
  EXPECT_EQ(base, 0);
  ASSERT_TRUE(split_grid_coordinate(-0.25, 8, base, t));
  EXPECT_EQ(base, 7);
  EXPECT_DOUBLE_EQ(t, 0.75);
  ASSERT_TRUE(split_grid_coordinate(-1e-30, 8, base, t));  // t would round to 1
  EXPECT_EQ(base, 0);
  EXPECT_LT(t, 1.0);
  EXPECT_FALSE(split_grid_coordinate(std::nan(""), 8, base, t));
  EXPECT_FALSE(split_grid_coordinate(INFINITY, 8, base, t));
}

TEST(MasDeposit, PeriodicWrapAtTheUpperEdge) {
  const std::ptrdiff_t n = 8;
  const double box = 100, h = box / n;
  Mesh mesh(n);
  SlabField<double> field(mesh.layout);
  ParticleSet one;
  one.pos = {(n - 0.25) * h, (n - 0.25) * h, 3 * h};  // CIC: 1/4 on node N-1, 3/4 on node 0 in x and y
  assign_mass(one, box, MassAssignment::CIC, 0.0, field, mesh.owners, MPI_COMM_SELF);
  const auto at = [&](std::ptrdiff_t x, std::ptrdiff_t y, std::ptrdiff_t z) {
    return field.real()[mesh.layout.real_index(x, y, z)];
  };
  EXPECT_NEAR(at(n - 1, n - 1, 3), 0.25 * 0.25, 1e-14);
  EXPECT_NEAR(at(0, n - 1, 3), 0.75 * 0.25, 1e-14);
  EXPECT_NEAR(at(n - 1, 0, 3), 0.25 * 0.75, 1e-14);
  EXPECT_NEAR(at(0, 0, 3), 0.75 * 0.75, 1e-14);
  EXPECT_NEAR(mesh_sum(field), 1.0, 1e-14);

  // PCS just above node 0 reaches node N-1 below it and node 2 above; with the interlacing shift
  // the particle at x = (N - 0.25) H sits at u = 0.25 of the next period.
  one.pos = {0.1 * h, (n - 0.25) * h, 0.0};
  assign_mass(one, box, MassAssignment::PCS, 0.5, field, mesh.owners, MPI_COMM_SELF);
  for (std::ptrdiff_t x : {n - 1, std::ptrdiff_t(0), std::ptrdiff_t(1), std::ptrdiff_t(2)})
    for (std::ptrdiff_t y : {n - 1, std::ptrdiff_t(0), std::ptrdiff_t(1), std::ptrdiff_t(2)}) {
      const double sx = static_cast<double>(x > n / 2 ? x - n : x) - 0.6;
      const double sy = static_cast<double>(y > n / 2 ? y - n : y) - 0.25;
      const double sz = (1.0) - 0.5;  // node z = 1 at distance 1/2 from u = 0.5
      EXPECT_NEAR(at(x, y, 1), bspline(4, sx) * bspline(4, sy) * bspline(4, sz), 1e-14) << x << "," << y;
    }
  EXPECT_NEAR(mesh_sum(field), 1.0, 1e-14);
}

TEST(MasWindow, ClosedForms) {
  const int n = 16;
  for (int p = 1; p <= 4; ++p) EXPECT_DOUBLE_EQ(mas_window(0, 0, 0, n, p), 1.0);
  EXPECT_NEAR(mas_window(n / 2, 0, 0, n, 2), std::pow(2 / kPi, 2), 1e-15);
  EXPECT_NEAR(mas_window(-n / 2, 0, 0, n, 2), std::pow(2 / kPi, 2), 1e-15);
  EXPECT_NEAR(mas_window(n / 2, -n / 2, n / 2, n, 1), std::pow(2 / kPi, 3), 1e-15);
  EXPECT_NEAR(mas_window(n / 2, n / 2, n / 2, n, 4), std::pow(2 / kPi, 12), 1e-15);
  const double s1 = std::sin(kPi / n) / (kPi / n), s3 = std::sin(3 * kPi / n) / (3 * kPi / n);
  EXPECT_NEAR(mas_window(1, -3, 0, n, 3), std::pow(s1 * s3, 3), 1e-15);
  EXPECT_NEAR(mas_window(1, 1, 1, n, 2), std::pow(s1, 6), 1e-15);
}

TEST(MasDeposit, ConservesMassForEveryScheme) {
  const std::ptrdiff_t n = 16;
  const double box = 37.5;
  Mesh mesh(n);
  SlabField<double> field(mesh.layout);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> position(0.0, box), weight(0.5, 2.0);
  ParticleSet particles;
  double total = 0;
  for (int i = 0; i < 3000; ++i) {
    for (int d = 0; d < 3; ++d) particles.pos.push_back(position(rng));
    particles.mass.push_back(weight(rng));
    total += particles.mass.back();
  }
  for (MassAssignment mas : kSchemes)
    for (double shift : {0.0, 0.5}) {
      const double returned = assign_mass(particles, box, mas, shift, field, mesh.owners, MPI_COMM_SELF);
      EXPECT_NEAR(returned, total, 1e-9);
      EXPECT_NEAR(mesh_sum(field), total, 1e-9) << to_string(mas) << " shift " << shift;
      for (std::ptrdiff_t x = 0; x < n; ++x)
        for (std::ptrdiff_t y = 0; y < n; ++y)
          for (std::ptrdiff_t z = n; z < mesh.layout.nz_padded(); ++z)
            ASSERT_EQ(field.real()[mesh.layout.real_index(x, y, z)], 0.0);
      to_density_contrast(field, returned);
      EXPECT_NEAR(mesh_sum(field), 0.0, 1e-9);
    }
}

// One particle deposited with an order-p scheme has, per axis, the Poisson-summed transform
// D(n) = Σ_m W(n + mN) e^{-2πi (n + mN) u / N}, W(n) = sinc^p(π n / N), and
// W(n + mN) / W(n) = ((-1)^m n / (n + mN))^p. So after deconvolution the modes must be
// Π_d Σ_m ((-1)^m n_d / (n_d + mN))^p e^{-2πi (n_d + mN) u_d / N}: this checks the deposit, the
// FFT sign convention and the window together.
TEST(MasWindow, DeconvolvedSingleParticleMatchesAliasSum) {
  const std::ptrdiff_t n = 8;
  const double box = 8.0;  // H = 1: u = x
  const double u[3] = {2.3, 5.71, 0.42};
  Mesh mesh(n);
  for (MassAssignment mas : {MassAssignment::CIC, MassAssignment::TSC, MassAssignment::PCS}) {
    const int p = mas_order(mas);
    SlabField<double> field(mesh.layout);
    SlabFft<double> fft(field, MPI_COMM_SELF, FFTW_ESTIMATE);
    ParticleSet one;
    one.pos.assign(u, u + 3);
    assign_mass(one, box, mas, 0.0, field, mesh.owners, MPI_COMM_SELF);
    fft.forward(field);
    deconvolve_window(field, mas);

    const long terms = p == 2 ? 200000 : p == 3 ? 20000 : 2000;
    std::vector<std::complex<double>> axis[3];
    for (int d = 0; d < 3; ++d)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        const double nd = static_cast<double>(signed_mode(i, n));
        std::complex<double> sum = std::polar(1.0, -2 * kPi * nd * u[d] / n);
        if (nd != 0)
          for (long m = -terms; m <= terms; ++m) {
            if (m == 0) continue;
            const double ratio = (m % 2 ? -1.0 : 1.0) * nd / (nd + static_cast<double>(m * n));
            double power = 1;
            for (int k = 0; k < p; ++k) power *= ratio;
            sum += power * std::polar(1.0, -2 * kPi * (nd + static_cast<double>(m * n)) * u[d] / n);
          }
        axis[d].push_back(sum);
      }
    const double tolerance = p == 2 ? 1e-6 : 1e-9;
    for (std::ptrdiff_t x = 0; x < n; ++x)
      for (std::ptrdiff_t y = 0; y < n; ++y)
        for (std::ptrdiff_t kz = 0; kz <= n / 2; ++kz) {
          const std::complex<double> expected = axis[0][x] * axis[1][y] * axis[2][kz];
          const std::complex<double> got = field.modes()[mesh.layout.complex_index(x, y, kz)];
          EXPECT_NEAR(std::abs(got - expected), 0.0, tolerance)
              << to_string(mas) << " " << x << "," << y << "," << kz;
        }
  }
}

// Forward transform of the deposit of `particles`, shifted by `shift` cells, with scheme `mas`.
SlabField<double> transformed_deposit(const Mesh& mesh, const ParticleSet& particles, double box,
                                      MassAssignment mas, double shift) {
  SlabField<double> field(mesh.layout);
  SlabFft<double> fft(field, MPI_COMM_SELF, FFTW_ESTIMATE);
  assign_mass(particles, box, mas, shift, field, mesh.owners, MPI_COMM_SELF);
  fft.forward(field);
  return field;
}

TEST(MasInterlace, ShiftedDepositIsTheDepositOfShiftedParticles) {
  const std::ptrdiff_t n = 8;
  const double box = 20.0, h = box / n;
  Mesh mesh(n);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> position(0.0, box - h / 2);
  ParticleSet particles, moved;
  for (int i = 0; i < 50; ++i)
    for (int d = 0; d < 3; ++d) {
      particles.pos.push_back(position(rng));
      moved.pos.push_back(particles.pos.back() + h / 2);
    }
  for (MassAssignment mas : {MassAssignment::CIC, MassAssignment::TSC, MassAssignment::PCS}) {
    SlabField<double> a(mesh.layout), b(mesh.layout);
    assign_mass(particles, box, mas, 0.5, a, mesh.owners, MPI_COMM_SELF);
    assign_mass(moved, box, mas, 0.0, b, mesh.owners, MPI_COMM_SELF);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a.real()[i], b.real()[i], 1e-12) << to_string(mas);
  }
}

// Particles on nodes: the CIC copy shifted by H/2 lands at cell centres and spreads 1/8 to each of
// 8 nodes, whose transform is a_n Π_d e^{-iπ n_d/N} cos(π n_d/N). Undoing the phase and averaging
// must give a_n (1 + Π_d cos(π n_d / N)) / 2, a real multiple of a_n.
TEST(MasInterlace, CombinesNodeParticlesWithTheCellCentreCopy) {
  const std::ptrdiff_t n = 8;
  const double box = 8.0;
  Mesh mesh(n);
  ParticleSet particles;
  particles.pos = {0, 0, 0, 3, 1, 7, 5, 6, 2, 7, 7, 7, 2, 4, 1};
  SlabField<double> a = transformed_deposit(mesh, particles, box, MassAssignment::CIC, 0.0);
  const SlabField<double> b = transformed_deposit(mesh, particles, box, MassAssignment::CIC, 0.5);
  const SlabField<double> original = transformed_deposit(mesh, particles, box, MassAssignment::CIC, 0.0);
  combine_interlaced(a, b);
  for (std::ptrdiff_t x = 0; x < n; ++x)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t kz = 0; kz <= n / 2; ++kz) {
        const double c = std::cos(kPi * signed_mode(x, n) / n) * std::cos(kPi * signed_mode(y, n) / n) *
                         std::cos(kPi * signed_mode(kz, n) / n);
        const std::size_t i = mesh.layout.complex_index(x, y, kz);
        const std::complex<double> expected = original.modes()[i] * (1 + c) / 2.0;
        EXPECT_NEAR(std::abs(a.modes()[i] - expected), 0.0, 1e-12) << x << "," << y << "," << kz;
      }
}

// Interlacing removes the leading (odd) aliases: at low k the interlaced, deconvolved transform of a
// particle is closer to the exact e^{-ik·x} than the plain deconvolved one.
TEST(MasInterlace, ReducesAliasingAtLowK) {
  const std::ptrdiff_t n = 16;
  const double box = 16.0;
  Mesh mesh(n);
  ParticleSet one;
  one.pos = {3.37, 10.81, 7.59};
  for (MassAssignment mas : {MassAssignment::CIC, MassAssignment::TSC}) {
    SlabField<double> plain = transformed_deposit(mesh, one, box, mas, 0.0);
    SlabField<double> interlaced = transformed_deposit(mesh, one, box, mas, 0.0);
    const SlabField<double> shifted = transformed_deposit(mesh, one, box, mas, 0.5);
    combine_interlaced(interlaced, shifted);
    deconvolve_window(plain, mas);
    deconvolve_window(interlaced, mas);
    double error_plain = 0, error_interlaced = 0;
    for (std::ptrdiff_t x = 0; x < n; ++x)
      for (std::ptrdiff_t y = 0; y < n; ++y)
        for (std::ptrdiff_t kz = 0; kz <= n / 4; ++kz) {
          const std::ptrdiff_t nx = signed_mode(x, n), ny = signed_mode(y, n);
          if (std::abs(nx) > n / 4 || std::abs(ny) > n / 4) continue;
          const double phase = -2 * kPi * (nx * one.pos[0] + ny * one.pos[1] + kz * one.pos[2]) / box;
          const std::complex<double> exact = std::polar(1.0, phase);
          const std::size_t i = mesh.layout.complex_index(x, y, kz);
          error_plain += std::norm(plain.modes()[i] - exact);
          error_interlaced += std::norm(interlaced.modes()[i] - exact);
        }
    EXPECT_LT(error_interlaced, 0.1 * error_plain) << to_string(mas);
  }
}

TEST(MasDeposit, RejectsNonFinitePositionsAndBadShifts) {
  const std::ptrdiff_t n = 8;
  Mesh mesh(n);
  SlabField<double> field(mesh.layout);
  ParticleSet bad;
  bad.pos = {1.0, std::nan(""), 2.0};
  EXPECT_THROW(assign_mass(bad, 10.0, MassAssignment::CIC, 0.0, field, mesh.owners, MPI_COMM_SELF), Error);
  ParticleSet good;
  good.pos = {1.0, 1.0, 1.0};
  EXPECT_THROW(assign_mass(good, 10.0, MassAssignment::CIC, 0.7, field, mesh.owners, MPI_COMM_SELF), Error);
}

}  // namespace
}  // namespace bispec
