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
#include "bispec/output/gadget_hdf5_writer.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "root_snapshot.hpp"

namespace bispec {
namespace {

constexpr double kBox = 200.0, kRedshift = 1.0, kOmegaM = 0.3;
constexpr int kParticles = 3000;

class RedshiftSpaceMeasure : public testing::SharedTempDirTest {
 protected:
  RedshiftSpaceMeasure() : SharedTempDirTest("bispec_rsd") {}

  // Every particle on rank 0; float velocities (integers, exact in the file).
  void write(const std::string& stem, const std::vector<double>& pos, const std::vector<float>& vel) {
    testing::write_root_snapshot(path(stem), kBox, kRedshift, kOmegaM, pos, vel, comm_);
  }

  Measurement measure(const std::string& stem, std::optional<int> rsd_axis, bool all_axes = false) {
    MeasureParams p;
    p.input = path(stem + ".hdf5");
    p.ngrid = 16;
    p.quiet = true;
    p.cache_dir = "none";
    p.shot_noise = ShotNoiseMode::None;
    p.rsd_axis = rsd_axis;
    p.rsd_all_axes = all_axes;
    p.multipoles = {0, 2};
    p.output = path("out_" + std::to_string(outputs_++) + ".h5");
    return run_measure(p, comm_);
  }
  int outputs_ = 0;
};

// Particles clustered along a few planes x = const, so that moving them changes the field, with
// integer velocities.
void clustered_particles(std::vector<double>& pos, std::vector<float>& vel) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, kBox);
  std::uniform_int_distribution<int> speed(-1500, 1500);
  for (int i = 0; i < kParticles; ++i) {
    for (int d = 0; d < 3; ++d)
      pos.push_back(d == 0 ? std::fmod(20.0 * (i % 5) + 0.1 * uniform(rng), kBox) : uniform(rng));
    for (int d = 0; d < 3; ++d) vel.push_back(static_cast<float>(speed(rng)));
  }
}

TEST_F(RedshiftSpaceMeasure, DisplacedByVelocityOverAH) {
  std::vector<double> pos, moved;
  std::vector<float> vel;
  clustered_particles(pos, vel);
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
  testing::expect_displaced_as_by_hand(rsd, expected, real);
}

// The mean of three values, as the test computes it.
double mean3(double a, double b, double c) { return (a + b + c) / 3; }

// Equal lengths and every element within 1e-12 relative (the runs' sums may be reduced in another order).
void expect_near(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  ASSERT_FALSE(want.empty());
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (std::isnan(want[i])) continue;  // an empty shell
    EXPECT_NEAR(got[i], want[i], 1e-12 * std::abs(want[i]) + 1e-9) << "row " << i;
  }
}

// --rsd-axis all stores in the usual columns the mean of three single-axis runs (--rsd-axis x, y, z,
// the line of sight that axis each time) and each run's own tables in the groups *_los_x ..., also
// when read back from the file.
TEST_F(RedshiftSpaceMeasure, EveryAxisStoresTheMeanOfThreeSingleAxisRuns) {
  std::vector<double> pos;
  std::vector<float> vel;
  clustered_particles(pos, vel);
  write("with_velocities", pos, vel);
  const Measurement all = measure("with_velocities", std::nullopt, true);
  const std::string file = path("out_" + std::to_string(outputs_ - 1) + ".h5");
  std::vector<Measurement> single;
  for (int axis = 0; axis < 3; ++axis) single.push_back(measure("with_velocities", axis));
  EXPECT_EQ(all.los, "all");
  const auto near = [](double got, double want) {
    return std::abs(got - want) <= 1e-12 * std::abs(want) + 1e-9;
  };
  double spread = 0;
  for (std::size_t b = 0; b < all.power().size(); ++b) {
    if (all.power().n_modes[b] == 0) continue;
    const auto &x = single[0].power(), &y = single[1].power(), &z = single[2].power();
    EXPECT_PRED2(near, all.power().P[b], mean3(x.P[b], y.P[b], z.P[b])) << "bin " << b;
    EXPECT_PRED2(near, all.power().multipoles.at("P0")[b], mean3(x.multipoles.at("P0")[b], y.multipoles.at("P0")[b], z.multipoles.at("P0")[b])) << "bin " << b;
    EXPECT_PRED2(near, all.power().multipoles.at("P2")[b], mean3(x.multipoles.at("P2")[b], y.multipoles.at("P2")[b], z.multipoles.at("P2")[b])) << "bin " << b;
    EXPECT_EQ(all.power().k_eff[b], x.k_eff[b]);
    spread = std::max(spread, std::abs(x.multipoles.at("P2")[b] - y.multipoles.at("P2")[b]) / std::abs(x.multipoles.at("P0")[b]));
  }
  EXPECT_GT(spread, 0.05);  // the three lines of sight differ: the mean is not one of them
  ASSERT_EQ(all.bispectrum().size(), single[0].bispectrum().size());
  ASSERT_GE(all.bispectrum().size(), 1u);  // 16^3 with dk = 3: the one equilateral bin
  for (std::size_t t = 0; t < all.bispectrum().size(); ++t) {
    const auto &x = single[0].bispectrum(), &y = single[1].bispectrum(), &z = single[2].bispectrum();
    for (const auto column : {&BispectrumTable::B, &BispectrumTable::Q, &BispectrumTable::var_gauss})
      EXPECT_PRED2(near, (all.bispectrum().*column)[t], mean3((x.*column)[t], (y.*column)[t], (z.*column)[t]))
          << "triangle " << t;
    for (const char* name : {"B0_1", "B2_1", "B2_2", "B2_3"}) {
      const auto column = [&](const BispectrumTable& b) { return b.multipoles.at(name)[t]; };
      EXPECT_PRED2(near, column(all.bispectrum()), mean3(column(x), column(y), column(z))) << name << " triangle " << t;
    }
    EXPECT_EQ(all.bispectrum().ntri[t], x.ntri[t]);
  }
  // Each axis's own tables, in memory and in the file.
  const Measurement read = read_measurement_hdf5(file);
  EXPECT_EQ(read.los, "all");
  for (const Measurement* m : {&all, &read}) {
    ASSERT_EQ(m->power_spectra.size(), 4u);  // the mean, then x, y, z
    ASSERT_EQ(m->bispectra.size(), 4u);
    EXPECT_EQ(spectrum_group(*m, m->power_spectra[0].key, "power"), "power");
    for (std::size_t a = 0; a < 3; ++a) {
      const SpectrumKey along("A", std::string(1, "xyz"[a]));
      EXPECT_EQ(m->power_spectra[a + 1].key, along);
      EXPECT_EQ(spectrum_group(*m, along, "bispectrum"), std::string("bispectrum_los_") + "xyz"[a]);
      expect_near(m->power(along).multipoles.at("P2"), single[a].power().multipoles.at("P2"));
      expect_near(m->bispectrum(along).B, single[a].bispectrum().B);
      expect_near(m->bispectrum(along).multipoles.at("B2_3"), single[a].bispectrum().multipoles.at("B2_3"));
    }
    expect_near(m->power().multipoles.at("P2"), all.power().multipoles.at("P2"));
    expect_near(m->bispectrum().multipoles.at("B2_1"), all.bispectrum().multipoles.at("B2_1"));
  }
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
