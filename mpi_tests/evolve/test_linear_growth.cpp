// Linear growth under `bispec evolve`'s PM solver (docs/conventions.md: Evolution): `bispec ics`
// particles (2LPT) at z = 49, 64^3 in 1600 Mpc/h, evolved to z = 0 with 10 and with 40 steps on a
// 128^3 PM mesh. P at k < 0.02 h/Mpc, from a direct Fourier sum over the particles mode by mode
// (the ICs' own modes: cosmic variance cancels), must grow by (D(0)/D(49))² of the project's D(z)
// within 0.5%. The DISABLED_ cases measure the other force kernels of docs/evolve.md the same way
// (--gtest_also_run_disabled_tests); they print and assert nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bispec/evolve/pm_evolution.hpp"
#include "bispec/theory/cosmology.hpp"
#include "evolve_support.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

constexpr int kParticles = 64;
constexpr double kBox = 1600;
constexpr double kStart = 49;

double power_growth(int steps, int pm_grid, const PmKernel& kernel, double* cross) {
  MPI_Comm comm = MPI_COMM_WORLD;
  const std::uint64_t n_total = static_cast<std::uint64_t>(kParticles) * kParticles * kParticles;
  ParticleSet particles = testing::ics_particles(kParticles, kBox, 7, kStart, comm);
  // k < 0.02 h/Mpc: |n|² < (0.02 / k_f)² = 25.9.
  const double kf = 2 * M_PI / kBox;
  const int n2_max = static_cast<int>(std::ceil(std::pow(0.02 / kf, 2)));
  const auto initial = testing::direct_modes(particles, n_total, kBox, n2_max, comm);
  PmRun run;
  run.box = kBox;
  run.z_start = kStart;
  run.z_out = {0};
  run.steps = steps;
  run.pm_grid = pm_grid;
  run.kernel = kernel;
  const Log log(comm, true);
  std::vector<std::complex<double>> final_modes;
  evolve_particles(particles, run, log, comm, [&](double, const ParticleSet& p, const std::vector<float>&) {
    final_modes = testing::direct_modes(p, n_total, kBox, n2_max, comm);
  });
  double p0 = 0, p1 = 0, x = 0;
  for (std::size_t m = 0; m < initial.size(); ++m) {
    p0 += std::norm(initial[m]);
    p1 += std::norm(final_modes[m]);
    x += std::real(final_modes[m] * std::conj(initial[m]));
  }
  *cross = x / p0;
  return p1 / p0;
}

class LinearGrowth : public ::testing::TestWithParam<int> {};

TEST_P(LinearGrowth, LowKPowerGrowsAsTheGrowthFactorSquared) {
  const Background background{CosmologyParams{}};
  const double expected = std::pow(background.growth_factor(0) / background.growth_factor(kStart), 2);
  double cross = 0;
  const double ratio = power_growth(GetParam(), 2 * kParticles, PmKernel{}, &cross);
  RecordProperty("ratio_over_expected", std::to_string(ratio / expected));
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(
        "[ growth ] %d steps: P(k<0.02) ratio / (D0/D49)^2 = %.5f, delta cross ratio / (D0/D49) = %.5f\n",
        GetParam(), ratio / expected, cross / std::sqrt(expected));
  EXPECT_NEAR(ratio / expected, 1.0, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Steps, LinearGrowth, ::testing::Values(10, 40));

// The candidates of docs/evolve.md's comparison, by pm_kernel_from_spec's names.

class KernelGrowth : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(KernelGrowth, Measure) {
  const Background background{CosmologyParams{}};
  const double expected = std::pow(background.growth_factor(0) / background.growth_factor(kStart), 2);
  double cross = 0;
  const PmKernel kernel = pm_kernel_from_spec(std::get<0>(GetParam()));
  const double ratio = power_growth(std::get<1>(GetParam()), 2 * kParticles, kernel, &cross);
  if (testing::rank_of(MPI_COMM_WORLD) == 0)
    std::printf("[ kernel ] %s, %d steps: P ratio %.5f, delta cross ratio %.5f\n", kernel.label().c_str(),
                std::get<1>(GetParam()), ratio / expected, cross / std::sqrt(expected));
}

INSTANTIATE_TEST_SUITE_P(DISABLED_Candidates, KernelGrowth,
                         ::testing::Combine(::testing::Values("4pt:exact:0:0:0", "4pt:exact:1:0:0.5",
                                                              "4pt:exact:0:0:0.5", "4pt:exact:2:0:0.5",
                                                              "4pt:optimal:0:0:0.5", "spectral:optimal:0:0:0.5",
                                                              "2pt:7pt:0:0:0.5", "2pt:7pt:0:0.5:0.5",
                                                              "4pt:exact:0:0.351:0.5"),
                                            ::testing::Values(10, 40)));

}  // namespace
}  // namespace bispec
