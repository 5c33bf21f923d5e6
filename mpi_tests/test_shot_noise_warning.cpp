// Poisson shot noise larger than the measured power (docs/conventions.md: Estimators): a lattice
// measured with --shot-noise poisson has raw power far below V/N in every bin, and the measurement
// says so (count and warning in the output); clustered particles do not trigger it, nor does
// --shot-noise none.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

constexpr double kBox = 200.0;

// Every particle on rank 0 (the pipeline distributes them); the metadata on every rank.
ParticleInput on_rank_zero(const std::vector<double>& pos) {
  ParticleInput input;
  input.info.path = "test";
  input.info.box = kBox;
  input.info.n_total = pos.size() / 3;
  input.info.weights = WeightSums::equal(pos.size() / 3);
  if (testing::rank_of(MPI_COMM_WORLD) == 0) input.particles.pos = pos;
  return input;
}

// np^3 particles at the nodes of an np^3 mesh: CIC gives δ = 0, so every bin's raw power is ~0.
std::vector<double> lattice(int np) {
  std::vector<double> pos;
  const double spacing = kBox / np;
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < np; ++j)
      for (int k = 0; k < np; ++k)
        for (const int c : {i, j, k}) pos.push_back(c * spacing);
  return pos;
}

// n particles in 8 tight clumps: raw power ~V/8, far above V/n.
std::vector<double> clumps(int n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(0.0, kBox), jitter(-0.5, 0.5);
  std::vector<double> centres(24);
  for (double& c : centres) c = uniform(rng);
  std::vector<double> pos;
  for (int p = 0; p < n; ++p)
    for (int d = 0; d < 3; ++d)
      pos.push_back(std::fmod(centres[static_cast<std::size_t>(3 * (p % 8) + d)] + jitter(rng) + kBox, kBox));
  return pos;
}

MeasureParams params_with(ShotNoiseMode mode) {
  MeasureParams p;
  p.ngrid = 16;
  p.quiet = true;
  p.cache_dir = "none";
  p.shot_noise = mode;
  return p;
}

int bins_with_modes(const PowerSpectrumTable& power) {
  int n = 0;
  for (const auto count : power.n_modes) n += count > 0 ? 1 : 0;
  return n;
}

TEST(ShotNoiseWarning, PoissonOnALatticeIsFlaggedInEveryBin) {
  const Measurement m =
      measure_particles(on_rank_zero(lattice(16)), params_with(ShotNoiseMode::Poisson), MPI_COMM_WORLD);
  ASSERT_GT(m.shot_noise, 0);
  EXPECT_EQ(m.shot_noise_exceeds_power, bins_with_modes(m.power()));
  EXPECT_NE(m.shot_noise_warning.find("exceeds the measured power"), std::string::npos)
      << m.shot_noise_warning;
  // The same count from the table alone, against the definition: raw power P + P_shot below P_shot.
  int below = 0;
  for (std::size_t b = 0; b < m.power().size(); ++b)
    if (m.power().n_modes[b] > 0 && m.power().P[b] + m.shot_noise < m.shot_noise) ++below;
  EXPECT_EQ(below, m.shot_noise_exceeds_power);

  // Written to the output's root attributes and read back.
  const std::string dir = testing::shared_temp_dir("bispec_shot_warning", MPI_COMM_WORLD);
  if (testing::rank_of(MPI_COMM_WORLD) == 0) {
    const std::string file = dir + "/m.h5";
    write_measurement_hdf5(m, file, false);
    const h5::Id f = h5::open_file(file);
    EXPECT_EQ(h5::read_attribute_integer(f.get(), "shot_noise_exceeds_power", "", file),
              m.shot_noise_exceeds_power);
    EXPECT_EQ(h5::read_attribute_string(f.get(), "shot_noise_warning", "", file), m.shot_noise_warning);
    EXPECT_EQ(read_measurement_hdf5(file).shot_noise_exceeds_power, m.shot_noise_exceeds_power);
    std::system(("rm -rf '" + dir + "'").c_str());
  }
}

TEST(ShotNoiseWarning, NotForClusteredParticlesNorWithoutSubtraction) {
  const Measurement clustered =
      measure_particles(on_rank_zero(clumps(4096)), params_with(ShotNoiseMode::Poisson), MPI_COMM_WORLD);
  ASSERT_GT(clustered.shot_noise, 0);
  EXPECT_EQ(clustered.shot_noise_exceeds_power, 0);
  EXPECT_TRUE(clustered.shot_noise_warning.empty());

  const Measurement none =
      measure_particles(on_rank_zero(lattice(16)), params_with(ShotNoiseMode::None), MPI_COMM_WORLD);
  EXPECT_EQ(none.shot_noise, 0);
  EXPECT_EQ(none.shot_noise_exceeds_power, 0);
  EXPECT_TRUE(none.shot_noise_warning.empty());
}

}  // namespace
}  // namespace bispec
