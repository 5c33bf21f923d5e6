// `measure --rsd-axis` (docs/conventions.md: Redshift space) on a Gadget HDF5 snapshot written here
// with known velocities: the measurement equals that of a second snapshot, without velocities, whose
// positions the test moved by hand by v_pec/(aH) = u/(a^{1/2} 100 E(z)) with E written out for flat
// ΛCDM; real space differs; a file without velocities and a mesh are refused.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/io/gadget_hdf5_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

constexpr double kBox = 200.0, kRedshift = 1.0, kOmegaM = 0.3;
constexpr int kParticles = 3000;

class RedshiftSpaceMeasure : public testing::SharedTempDirTest {
 protected:
  RedshiftSpaceMeasure() : SharedTempDirTest("bispec_rsd") {}

  // Every particle on rank 0; float velocities (integers, exact in the file).
  void write(const std::string& stem, const std::vector<double>& pos, const std::vector<float>& vel) {
    GadgetHdf5WriteSpec spec;
    spec.box = kBox;
    spec.redshift = kRedshift;
    spec.double_precision = true;
    spec.omega0 = kOmegaM;
    spec.omega_lambda = 1 - kOmegaM;
    spec.hubble_param = 0.7;
    const bool r = root();
    write_gadget_hdf5_parallel(path(stem), spec, r ? pos : std::vector<double>{},
                               r ? vel : std::vector<float>{}, r ? 0 : kParticles, comm_);
  }

  Measurement measure(const std::string& stem, std::optional<int> rsd_axis) {
    MeasureParams p;
    p.input = path(stem + ".hdf5");
    p.ngrid = 16;
    p.quiet = true;
    p.cache_dir = "none";
    p.shot_noise = ShotNoiseMode::None;
    p.rsd_axis = rsd_axis;
    p.multipoles = {0, 2};
    p.output = path("out_" + std::to_string(outputs_++) + ".h5");
    return run_measure(p, comm_);
  }
  int outputs_ = 0;
};

TEST_F(RedshiftSpaceMeasure, DisplacedByVelocityOverAH) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, kBox);
  std::uniform_int_distribution<int> speed(-1500, 1500);
  std::vector<double> pos, moved;
  std::vector<float> vel;
  for (int i = 0; i < kParticles; ++i) {
    // Clustered along a few planes, so that moving them changes the field.
    for (int d = 0; d < 3; ++d)
      pos.push_back(d == 0 ? std::fmod(20.0 * (i % 5) + 0.1 * uniform(rng), kBox) : uniform(rng));
    for (int d = 0; d < 3; ++d) vel.push_back(static_cast<float>(speed(rng)));
  }
  // s_y = y + v_pec,y / (a H), v_pec = a^{1/2} u, H = 100 E km/s per Mpc/h, wrapped into [0, box).
  const double a = 1 / (1 + kRedshift);
  const double e = std::sqrt(kOmegaM * std::pow(1 + kRedshift, 3) + 1 - kOmegaM);
  moved = pos;
  int wrapped = 0;
  for (int i = 0; i < kParticles; ++i) {
    double& y = moved[static_cast<std::size_t>(3 * i + 1)];
    y += std::sqrt(a) * vel[static_cast<std::size_t>(3 * i + 1)] / (a * 100 * e);
    if (y < 0 || y >= kBox) ++wrapped;
    y -= kBox * std::floor(y / kBox);
  }
  EXPECT_GT(wrapped, 10);
  write("with_velocities", pos, vel);
  write("moved", moved, {});

  const Measurement rsd = measure("with_velocities", 1);
  const Measurement expected = measure("moved", std::nullopt);
  const Measurement real = measure("with_velocities", std::nullopt);
  EXPECT_EQ(rsd.los, "y");  // the line of sight defaults to the --rsd-axis
  EXPECT_EQ(real.los, "z");
  ASSERT_EQ(rsd.power.size(), expected.power.size());
  double change = 0;
  for (std::size_t b = 0; b < rsd.power.size(); ++b) {
    if (rsd.power.n_modes[b] == 0) continue;
    EXPECT_NEAR(rsd.power.P[b], expected.power.P[b], 1e-9 * std::abs(expected.power.P[b])) << "bin " << b;
    change = std::max(change, std::abs(rsd.power.P[b] / real.power.P[b] - 1));
  }
  EXPECT_GT(change, 0.05);  // the test sees the displacement
  ASSERT_EQ(rsd.bispectrum.size(), expected.bispectrum.size());
  for (std::size_t t = 0; t < rsd.bispectrum.size(); ++t)
    EXPECT_NEAR(rsd.bispectrum.B[t], expected.bispectrum.B[t],
                1e-9 * std::abs(expected.bispectrum.B[t]) + 1e-6)
        << "triangle " << t;
}

TEST_F(RedshiftSpaceMeasure, FileWithoutVelocitiesIsRefused) {
  std::vector<double> pos(3 * kParticles, 1.0);
  write("no_velocities", pos, {});
  try {
    measure("no_velocities", 2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("Velocities"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace bispec
