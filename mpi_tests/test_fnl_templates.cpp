// The primordial templates end to end (docs/conventions.md: Initial conditions, "Templates"): `ics
// --template T --mesh-out` at fNL = +f and −f on the same seeds, `measure` of each linear field, and
// half their difference, (B₊ − B₋)/2 = f B0_T + O(f³) (the Gaussian part cancels exactly), against
// `theory bispectrum --from` (which takes T from the file's fnl_template): B0 at the effective
// triangles, and B0_bin of --bin-average, B0 averaged over each bin's fundamental triangles, which is
// what a bin measures. The same comparison against another template's theory must fail, so a kernel
// swapped for another template's cannot pass.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/theory/run_theory.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

using testing::rank_of;

constexpr int kParticles = 32;
constexpr double kBox = 1000.0, kFnl = 100.0, kRedshift = 0.0;
constexpr int kSeeds = 4;
// Below 0.6 k_Ny of the 32^3 mesh for the checks against B0_bin.
constexpr double kBinnedKmax = 0.06;

// The linear field of one member, measured: ics writes it with --mesh-out, measure reads it back.
std::string measured_member(const std::string& dir, PrimordialTemplate shape, long long seed, double fnl) {
  const std::string tag = dir + "/" + to_string(shape) + "_" + std::to_string(seed) + (fnl > 0 ? "_p" : "_m");
  IcsParams ics;
  ics.particles = kParticles;
  ics.box = kBox;
  ics.seed = seed;
  ics.fnl = fnl;
  ics.fnl_template = shape;
  ics.redshift = kRedshift;
  ics.output = tag + "_snap";
  ics.mesh_out = tag + "_lin.h5";
  ics.quiet = true;
  ics.threads = 1;
  run_ics(ics, MPI_COMM_WORLD);
  MeasureParams m;
  m.input = ics.mesh_out;
  m.dk = 1;
  m.quiet = true;
  m.threads = 1;
  m.cache_dir = dir + "/cache";
  m.output = tag + "_bk.h5";
  run_measure(m, MPI_COMM_WORLD);
  return m.output;
}

// B0 of `theory bispectrum --from FILE` at its effective triangles (`column` B0), or averaged over its
// bins (B0_bin); `shape` given as --template when set, else the file's fnl_template is used.
std::vector<double> theory_b0(const std::string& from, const std::string& output,
                              const PrimordialTemplate* shape, const char* column = "B0") {
  TheoryParams t;
  t.action = TheoryAction::bispectrum;
  t.from = from;
  t.output = output;
  t.quiet = true;
  t.bin_average = std::string(column) == "B0_bin";
  if (shape) {
    t.primordial = *shape;
    t.primordial_given = true;
  }
  run_theory(t, MPI_COMM_WORLD);
  if (rank_of(MPI_COMM_WORLD) != 0) return {};
  const h5::Id file = h5::open_file(output);
  const h5::Id group = h5::open_group(file.get(), "bispectrum", output);
  return h5::read_dataset_1d<double>(group.get(), column, output);
}

// Half the difference of the ±f members per seed, per triangle row (rank 0).
struct PairedDifferences {
  Measurement plus;                       // the first seed's +f member (rows, effective triangles)
  std::vector<std::vector<double>> half;  // [seed][row]
};

struct Agreement {
  double amplitude = 0, amplitude_err = 0;  // inverse-variance weighted mean of d / B0
  double chi2_per_row = 0;                  // Σ (d̄ − B0)² / σ²(d̄) over the rows, per row
  int rows = 0;
};

// d̄ and its error from the scatter over seeds, against `b0`, over rows with triangles and k < kmax (h/Mpc).
Agreement agreement(const PairedDifferences& pairs, const std::vector<double>& b0, double kmax = 0.1) {
  Agreement a;
  double sum_w = 0, sum_wr = 0, chi2 = 0;
  const auto seeds = static_cast<double>(pairs.half.size());
  for (std::size_t t = 0; t < b0.size(); ++t) {
    if (pairs.plus.bispectrum().ntri[t] == 0 || !std::isfinite(b0[t]) || b0[t] == 0) continue;
    if (pairs.plus.bispectrum().k3_eff[t] >= kmax) continue;
    double mean = 0, var = 0;
    for (const auto& d : pairs.half) mean += d[t] / seeds;
    for (const auto& d : pairs.half) var += (d[t] - mean) * (d[t] - mean) / (seeds - 1);
    const double var_mean = var / seeds;
    const double ratio = mean / b0[t], var_ratio = var_mean / (b0[t] * b0[t]);
    sum_w += 1 / var_ratio;
    sum_wr += ratio / var_ratio;
    chi2 += (mean - b0[t]) * (mean - b0[t]) / var_mean;
    ++a.rows;
  }
  a.amplitude = sum_wr / sum_w;
  a.amplitude_err = 1 / std::sqrt(sum_w);
  a.chi2_per_row = chi2 / a.rows;
  return a;
}

PairedDifferences paired_differences(const std::string& dir, PrimordialTemplate shape,
                                     std::string& first_plus) {
  PairedDifferences pairs;
  for (int s = 0; s < kSeeds; ++s) {
    const std::string plus = measured_member(dir, shape, 100 + s, kFnl);
    const std::string minus = measured_member(dir, shape, 100 + s, -kFnl);
    if (s == 0) first_plus = plus;
    if (rank_of(MPI_COMM_WORLD) != 0) continue;
    const Measurement p = read_measurement_hdf5(plus), m = read_measurement_hdf5(minus);
    std::vector<double> d(p.bispectrum().B.size());
    for (std::size_t t = 0; t < d.size(); ++t) d[t] = (p.bispectrum().B[t] - m.bispectrum().B[t]) / 2;
    pairs.half.push_back(d);
    if (s == 0) pairs.plus = p;
  }
  return pairs;
}

TEST(FnlTemplates, PairedLinearFieldsFollowTheirTemplateAndNoOther) {
  const std::string dir = testing::shared_temp_dir("bispec_templates", MPI_COMM_WORLD);
  ASSERT_FALSE(dir.empty());
  const PrimordialTemplate shapes[3] = {PrimordialTemplate::local, PrimordialTemplate::equilateral,
                                        PrimordialTemplate::orthogonal};
  for (const PrimordialTemplate shape : shapes) {
    std::string first_plus;
    const PairedDifferences pairs = paired_differences(dir, shape, first_plus);
    // The file's own template (fnl_template, from ics through measure), then every template given.
    const std::string stem = dir + "/" + to_string(shape) + "_theory";
    const std::vector<double> own = theory_b0(first_plus, stem + ".h5", nullptr);
    const std::vector<double> binned = theory_b0(first_plus, stem + "_bin.h5", nullptr, "B0_bin");
    std::vector<double> given[3];
    for (int o = 0; o < 3; ++o)
      given[o] = theory_b0(first_plus, stem + "_as_" + to_string(shapes[o]) + ".h5", &shapes[o]);
    if (rank_of(MPI_COMM_WORLD) != 0) continue;
    SCOPED_TRACE(to_string(shape));
    EXPECT_EQ(pairs.plus.fnl_template, shape);
    ASSERT_EQ(own.size(), pairs.plus.bispectrum().B.size());
    const Agreement right = agreement(pairs, own);
    ASSERT_GT(right.rows, 30);
    std::printf("[templates] %-11s vs own theory: amplitude %.3f +- %.3f, chi2/row %.2f over %d rows\n",
                to_string(shape), right.amplitude, right.amplitude_err, right.chi2_per_row, right.rows);
    EXPECT_NEAR(right.amplitude, 1.0, 0.1);
    EXPECT_LT(right.chi2_per_row, 6.0);
    // The bin average describes the fields at least as well, below 0.6 k_Ny. Four seeds of 32^3 are too
    // few for the shape sets (bench/fnl_templates.sh tests those on 8 seeds of 64^3 and 128^3).
    const Agreement averaged = agreement(pairs, binned, kBinnedKmax);
    std::printf("[templates] %-11s vs own B0_bin: amplitude %.3f +- %.3f, chi2/row %.2f over %d rows\n",
                to_string(shape), averaged.amplitude, averaged.amplitude_err, averaged.chi2_per_row,
                averaged.rows);
    EXPECT_NEAR(averaged.amplitude, 1.0, 0.15);
    EXPECT_LT(averaged.chi2_per_row, 6.0);
    for (int o = 0; o < 3; ++o) {
      const Agreement a = agreement(pairs, given[o]);
      if (shapes[o] == shape) {
        EXPECT_DOUBLE_EQ(a.amplitude, right.amplitude);  // --template T is the file's own T
        continue;
      }
      std::printf("[templates] %-11s vs %-11s: amplitude %.3f +- %.3f, chi2/row %.2f\n", to_string(shape),
                  to_string(shapes[o]), a.amplitude, a.amplitude_err, a.chi2_per_row);
      // Another template's B0 must fail the same criteria, by a wide margin.
      EXPECT_TRUE(std::abs(a.amplitude - 1.0) > 0.3 || a.chi2_per_row > 3 * 6.0);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank_of(MPI_COMM_WORLD) == 0) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bispec
