// Shot noise of cross-spectra (docs/conventions.md: Estimators) on Poisson samples, at whatever rank
// count the binary runs on: B − B_shot and P − P_shot consistent with zero, |mean z| < 3/√n over the
// triangles (shells) with z = value/σ and σ² from var_gauss (the Gaussian variance of P), for
//   - one catalogue written to two files (two inputs, two tracers whose objects sit at the same
//     places: every cross B has the terms of two legs on one input, P_AB(k_c) P_shot, which are far
//     from zero here),
//   - one file given twice with different mass assignments (one tracer: every term),
//   - two independent catalogues (no term at all).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bispec/output/gadget_hdf5_writer.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

constexpr double kBox = 500.0;
constexpr int kParticles = 40000;

std::vector<double> poisson_positions(std::uint64_t seed) {
  std::vector<double> pos(3 * static_cast<std::size_t>(kParticles));
  for (std::size_t i = 0; i < pos.size(); ++i) pos[i] = kBox * testing::uniform01(seed * 1000003ULL + i);
  return pos;
}

// Mean of value/σ over the rows, in units of its own error 1/√n.
template <class Value, class Sigma>
double mean_z(std::size_t rows, Value value, Sigma sigma) {
  double sum = 0;
  for (std::size_t r = 0; r < rows; ++r) sum += value(r) / sigma(r);
  return sum / std::sqrt(static_cast<double>(rows));
}

// `twin`: the inputs are two files of the same objects.
void expect_consistent_with_zero(const Measurement& m, bool shot_terms_expected, bool twin) {
  ASSERT_FALSE(m.bispectra.empty());
  for (const auto& [key, t] : m.bispectra) {
    const double z = mean_z(
        t.size(), [&](std::size_t r) { return t.B[r]; },
        [&](std::size_t r) { return std::sqrt(t.var_gauss[r]); });
    EXPECT_LT(std::abs(z), 3.0) << "bispectrum_" << key.letters;
    // The subtracted terms themselves are many σ away from zero where legs share an input.
    const bool mixed = key.letters != "AAA" && key.letters != "BBB";
    const double shot_z = mean_z(
        t.size(), [&](std::size_t r) { return t.B_shot[r]; },
        [&](std::size_t r) { return std::sqrt(t.var_gauss[r]); });
    if (shot_terms_expected || !mixed)
      EXPECT_GT(shot_z, 4.0) << "bispectrum_" << key.letters;
    else
      EXPECT_LT(std::abs(shot_z), 3.0) << "bispectrum_" << key.letters;
  }
  // Gaussian variance of a power over M modes (M/2 independent): (P_xx P_yy + P_xy²)·2/M with total
  // (signal + noise) powers; the noise is in P_xy where x and y are one file.
  const auto table = [&](const std::string& xy) -> const PowerSpectrumTable& {
    for (const auto& p : m.power_spectra)
      if (p.key.letters == xy) return p.table;
    throw std::runtime_error("no power_" + xy);
  };
  const auto total = [&](const std::string& xy, std::size_t r) {
    const bool shared = xy[0] == xy[1] || m.inputs[0].input == m.inputs[1].input;
    return table(xy).P[r] + (shared ? m.inputs[static_cast<std::size_t>(xy[0] - 'A')].shot_noise : 0.0);
  };
  for (const std::string xy : {"AA", "AB", "BB"}) {
    const PowerSpectrumTable& p = table(xy);
    // One catalogue in two files is two tracers: their cross power keeps its noise, P_shot.
    const double expected = xy == "AB" && twin ? m.inputs[0].shot_noise : 0.0;
    const double z = mean_z(
        p.size(), [&](std::size_t r) { return p.P[r] - expected; },
        [&](std::size_t r) {
          return std::sqrt(2.0 *
                           (total(std::string(2, xy[0]), r) * total(std::string(2, xy[1]), r) +
                            total(xy, r) * total(xy, r)) /
                           static_cast<double>(p.n_modes[r]));
        });
    EXPECT_LT(std::abs(z), 3.0) << "power_" << xy;
  }
}

class CrossShotNoise : public testing::SharedTempDirTest {
 protected:
  CrossShotNoise() : SharedTempDirTest("bispec_cross_shot") {}

  Measurement measure(const std::string& a, const std::string& b, const std::string& name,
                      MassAssignment mas_b = MassAssignment::TSC) {
    MeasureParams p;
    p.quiet = true;
    p.cache_dir = "none";
    p.ngrid = 32;
    p.dk = 1;
    p.mas = MassAssignment::TSC;
    p.interlace = true;
    p.shot_noise = ShotNoiseMode::Poisson;
    p.input = a;
    p.more_inputs[0].input = b;
    p.more_inputs[0].mas = mas_b;
    p.combinations = {"AAA", "AAB", "ABA", "BAA", "ABB", "BBB"};
    p.output = path(name + ".h5");
    run_measure(p, comm_);
    MPI_Barrier(comm_);
    return read_measurement_hdf5(p.output);
  }
};

TEST_F(CrossShotNoise, PoissonSamplesGiveZeroAfterSubtraction) {
  if (root()) {
    GadgetHdf5WriteSpec spec;
    spec.box = kBox;
    write_gadget_hdf5(path("a"), spec, poisson_positions(1));
    write_gadget_hdf5(path("a_twin"), spec, poisson_positions(1));
    write_gadget_hdf5(path("c"), spec, poisson_positions(2));
  }
  MPI_Barrier(comm_);
  const std::string a = path("a.hdf5"), twin = path("a_twin.hdf5"), c = path("c.hdf5");
  if (!root()) {
    measure(a, twin, "twin");
    measure(a, a, "same", MassAssignment::PCS);
    measure(a, c, "independent");
    return;
  }
  {
    SCOPED_TRACE("one catalogue in two files");
    expect_consistent_with_zero(measure(a, twin, "twin"), true, true);
  }
  {
    SCOPED_TRACE("one file twice, TSC and PCS");
    const Measurement m = measure(a, a, "same", MassAssignment::PCS);
    EXPECT_EQ(m.inputs[1].mas, "pcs");
    expect_consistent_with_zero(m, true, false);
  }
  {
    SCOPED_TRACE("independent catalogues");
    expect_consistent_with_zero(measure(a, c, "independent"), false, false);
  }
}

}  // namespace
}  // namespace bispec
