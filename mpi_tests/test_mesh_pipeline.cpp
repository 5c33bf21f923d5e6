// A mesh file through the whole `measure` pipeline (reader, FFT, shells, triangle sums, output
// rows) against the brute-force mode sum, on 1, 2, … ranks (sub-communicators of the world); and
// three mesh files' cross-spectra and their multipoles.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "bispec/estimate/multipoles.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/pipeline/measure.hpp"
#include "cross_tables.hpp"
#include "direct_sum.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

using testing::power_of;
using testing::table_of;

constexpr int kN = 32;
constexpr double kBox = 250.0;

TEST(MeshPipeline, MatchesDirectSumAtEveryRankCount) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string dir = testing::shared_temp_dir("bispec_mesh", MPI_COMM_WORLD);
  const std::string mesh_path = dir + "/delta.h5";
  const std::vector<double> values = testing::quadratic_field(11, kN, 0.5);
  if (rank == 0) write_mesh_hdf5(mesh_path, "delta", kN, kBox, values, false, 1.0);
  MPI_Barrier(MPI_COMM_WORLD);

  const testing::DirectSum direct(values, kN);
  const double volume = kBox * kBox * kBox;
  for (int s = 1; s <= size; ++s) {
    MPI_Comm sub = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, rank < s ? 0 : MPI_UNDEFINED, rank, &sub);
    if (sub == MPI_COMM_NULL) continue;
    MeasureParams p;
    p.input = mesh_path;
    p.quiet = true;
    p.cache_dir = "none";  // compare freshly computed counts with the direct sum
    p.output = dir + "/out_" + std::to_string(s) + ".h5";
    run_measure(p, sub);
    MPI_Comm_free(&sub);
    if (rank != 0) continue;
    // Check what the user gets: the rows as written to the file.
    const Measurement m = read_measurement_hdf5(p.output);
    SCOPED_TRACE(std::to_string(s) + " ranks");
    EXPECT_EQ(m.ngrid, kN);
    EXPECT_DOUBLE_EQ(m.box_size, kBox);
    EXPECT_DOUBLE_EQ(m.redshift, 1.0);
    EXPECT_EQ(m.n_ranks, s);
    EXPECT_EQ(m.shot_noise_mode, "none");
    ASSERT_EQ(m.power().size(), 5u);
    for (std::size_t b = 0; b < m.power().size(); ++b) {
      const auto shell = direct.shell(1.5 + 3 * b, 4.5 + 3 * b);
      EXPECT_NEAR(m.power().P[b] / direct.power(shell, volume), 1.0, 1e-6);
    }
    ASSERT_EQ(m.bispectrum().size(), 9u);  // closed triangles of 3 shells
    for (std::size_t t = 0; t < m.bispectrum().size(); ++t) {
      const int i = m.bispectrum().i1[t], j = m.bispectrum().i2[t], l = m.bispectrum().i3[t];
      const auto ref = direct.triangle(direct.shell(1.5 + 3 * i, 4.5 + 3 * i), direct.shell(1.5 + 3 * j, 4.5 + 3 * j),
                                       1.5 + 3 * l, 4.5 + 3 * l);
      EXPECT_EQ(m.bispectrum().ntri[t], ref.count);
      const double b_ref = volume * volume * ref.sum_re / static_cast<double>(ref.count);
      EXPECT_NEAR(m.bispectrum().B[t] / b_ref, 1.0, 1e-5) << i << j << l;
      const double p1 = m.bispectrum().P_k1[t], p2 = m.bispectrum().P_k2[t], p3 = m.bispectrum().P_k3[t];
      EXPECT_NEAR(m.bispectrum().Q[t], m.bispectrum().B[t] / (p1 * p2 + p1 * p3 + p2 * p3), 1e-12 * std::abs(m.bispectrum().Q[t]));
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

// Cross-spectra of three independent mesh files through the whole pipeline, against the direct sum
// over the same mode triples, and a field crossed with a copy of itself against its auto-spectra.
constexpr int kCrossN = 24;
constexpr std::uint64_t kCrossSeeds[3] = {31, 32, 33};

TEST(MeshPipeline, CrossSpectraMatchDirectSumsAtEveryRankCount) {
  const int rank = testing::rank_of(MPI_COMM_WORLD), size = testing::size_of(MPI_COMM_WORLD);
  const std::string dir = testing::shared_temp_dir("bispec_cross", MPI_COMM_WORLD);
  std::vector<std::vector<double>> values;
  const std::string names[3] = {dir + "/a.h5", dir + "/b.h5", dir + "/c.h5"};
  for (int k = 0; k < 3; ++k) {
    values.push_back(testing::quadratic_field(kCrossSeeds[k], kCrossN, 0.5));
    if (rank == 0) write_mesh_hdf5(names[k], "delta", kCrossN, kBox, values.back(), false, 1.0);
  }
  if (rank == 0) write_mesh_hdf5(dir + "/a_copy.h5", "delta", kCrossN, kBox, values[0], false, 1.0);
  MPI_Barrier(MPI_COMM_WORLD);
  const testing::DirectSum direct[3] = {{values[0], kCrossN}, {values[1], kCrossN}, {values[2], kCrossN}};
  const double volume = kBox * kBox * kBox;
  const auto shell = [&](int b) { return direct[0].shell(1.0 + 2 * b, 3.0 + 2 * b); };

  for (int s = 1; s <= size; ++s) {
    MPI_Comm sub = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, rank < s ? 0 : MPI_UNDEFINED, rank, &sub);
    if (sub == MPI_COMM_NULL) continue;
    MeasureParams p;
    p.quiet = true;
    p.cache_dir = "none";
    p.dk = 2;
    p.precision = Precision::Double;
    p.input = names[0];
    p.more_inputs[0].input = names[1];
    p.more_inputs[1].input = names[2];
    p.combinations = {"AAB", "ABA", "BAA", "ABC", "AAA"};
    p.multipoles = {0, 2, 4, 6};  // about z, the default line of sight
    p.output = dir + "/abc_" + std::to_string(s) + ".h5";
    run_measure(p, sub);
    // A crossed with a copy of itself (another file: another field with the same values), every
    // combination; and A alone.
    MeasureParams self = p;
    self.more_inputs = {};
    self.combinations.clear();
    self.more_inputs[0].input = dir + "/a_copy.h5";
    self.output = dir + "/self_" + std::to_string(s) + ".h5";
    run_measure(self, sub);
    MeasureParams alone = self;
    alone.more_inputs = {};
    alone.output = dir + "/alone_" + std::to_string(s) + ".h5";
    run_measure(alone, sub);
    MPI_Comm_free(&sub);
    if (rank != 0) continue;
    SCOPED_TRACE(std::to_string(s) + " ranks");

    const Measurement m = read_measurement_hdf5(p.output);
    ASSERT_EQ(m.inputs.size(), 3u);
    EXPECT_EQ(m.inputs[1].input, names[1]);
    EXPECT_EQ(m.inputs[2].letter, "C");
    EXPECT_EQ(m.power().size(), 0u);  // no group `power` with several inputs
    ASSERT_EQ(m.power_spectra.size(), 6u);  // AA AB AC BB BC CC
    const PowerSpectrumTable& pab = power_of(m, "AB");
    const PowerSpectrumTable& paa = power_of(m, "AA");
    for (std::size_t b = 0; b < pab.size(); ++b) {
      const auto modes = shell(static_cast<int>(b));
      EXPECT_NEAR(pab.P[b], direct[0].cross_power(direct[1], modes, volume), 1e-6 * paa.P[b]) << "bin " << b;
      EXPECT_NEAR(power_of(m, "BC").P[b], direct[1].cross_power(direct[2], modes, volume), 1e-6 * paa.P[b]);
      EXPECT_EQ(pab.multipoles.at("P0")[b], pab.P[b]);
      for (const int ell : {2, 4, 6}) {
        const double ref = (2 * ell + 1) * direct[0].cross_power(direct[1], modes, volume, testing::legendre_reference(ell, 2));
        EXPECT_NEAR(power_multipole(pab, ell)[b], ref, 1e-6 * paa.P[b]) << "bin " << b << " ell " << ell;
        EXPECT_GT(power_multipole(pab, ell, MultipolePart::var_gauss)[b], 0.0);
      }
    }
    ASSERT_EQ(m.bispectra.size(), 5u);
    int checked = 0;
    for (const std::string letters : {"AAB", "ABA", "BAA", "ABC", "AAA"}) {
      const BispectrumTable& t = table_of(m, letters);
      ASSERT_GT(t.size(), 3u);
      for (std::size_t r = 0; r < t.size(); ++r) {
        const int i = t.i1[r], j = t.i2[r], l = t.i3[r];
        const auto& x = direct[letters[0] - 'A'];
        const auto ref =
            x.cross_triangle(direct[letters[1] - 'A'], direct[letters[2] - 'A'], shell(i), shell(j), 1.0 + 2 * l, 3.0 + 2 * l);
        ASSERT_EQ(t.ntri[r], ref.count);
        const double b_ref = volume * volume * ref.sum_re / static_cast<double>(ref.count);
        // Independent fields: a cross B scatters around 0; the scale is the auto B's spread.
        const double scale = std::abs(b_ref) + std::sqrt(t.var_gauss[r]) * 1e-3;
        EXPECT_NEAR(t.B[r], b_ref, 1e-6 * scale) << letters << " " << i << j << l;
        EXPECT_EQ(t.B_shot[r], 0.0);
        // The multipoles with L_ell about z on each sorted leg (docs/conventions.md: Redshift space).
        EXPECT_EQ(t.multipoles.at("B0_1")[r], t.B[r]);
        for (const int ell : {2, 4, 6})
          for (int leg = 0; leg < 3; ++leg) {
            std::array<testing::DirectWeight, 3> w;
            w[static_cast<std::size_t>(leg)] = testing::legendre_reference(ell, 2);
            const auto weighted = x.cross_triangle(direct[letters[1] - 'A'], direct[letters[2] - 'A'], shell(i), shell(j),
                                                   1.0 + 2 * l, 3.0 + 2 * l, w[0], w[1], w[2]);
            const double ref_ell = (2 * ell + 1) * volume * volume * weighted.sum_re / static_cast<double>(ref.count);
            const double scale_ell = std::abs(ref_ell) + (2 * ell + 1) * std::sqrt(t.var_gauss[r]) * 1e-3;
            EXPECT_NEAR(bispectrum_multipole(t, ell, leg)[r], ref_ell, 1e-6 * scale_ell)
                << letters << " " << i << j << l << " ell " << ell << " leg " << leg;
            EXPECT_EQ(bispectrum_multipole(t, ell, leg, MultipolePart::shot)[r], 0.0);
            EXPECT_GT(bispectrum_multipole(t, ell, leg, MultipolePart::var_gauss)[r], 0.0);
          }
        ++checked;
      }
    }
    EXPECT_GT(checked, 20);

    const Measurement one = read_measurement_hdf5(alone.output);
    const Measurement twice = read_measurement_hdf5(self.output);
    EXPECT_TRUE(one.inputs.empty());
    ASSERT_EQ(twice.bispectra.size(), 8u);  // AAA AAB ABA ABB BAA BAB BBA BBB
    EXPECT_EQ(twice.bispectra[1].key.letters, "AAB");
    for (const auto& [key, t] : twice.bispectra) {
      ASSERT_EQ(t.size(), one.bispectrum().size());
      for (std::size_t r = 0; r < t.size(); ++r) {
        EXPECT_NEAR(t.B[r], one.bispectrum().B[r], 1e-6 * std::abs(one.bispectrum().B[r])) << key.letters;
        EXPECT_NEAR(t.var_gauss[r], one.bispectrum().var_gauss[r], 1e-6 * one.bispectrum().var_gauss[r]) << key.letters;
        EXPECT_NEAR(t.Q[r], one.bispectrum().Q[r], 1e-6 * std::abs(one.bispectrum().Q[r])) << key.letters;
        // The multipoles of a field crossed with its copy are its auto multipoles, variances too.
        for (const int ell : {2, 4, 6})
          for (int leg = 0; leg < 3; ++leg) {
            const double auto_ell = bispectrum_multipole(one.bispectrum(), ell, leg)[r];
            const double auto_var = bispectrum_multipole(one.bispectrum(), ell, leg, MultipolePart::var_gauss)[r];
            EXPECT_NEAR(bispectrum_multipole(t, ell, leg)[r], auto_ell,
                        1e-6 * (std::abs(auto_ell) + std::sqrt(auto_var)))
                << key.letters << " ell " << ell << " leg " << leg;
            EXPECT_NEAR(bispectrum_multipole(t, ell, leg, MultipolePart::var_gauss)[r], auto_var, 1e-6 * auto_var)
                << key.letters << " ell " << ell << " leg " << leg;
          }
      }
    }
    for (std::size_t b = 0; b < one.power().size(); ++b) {
      EXPECT_NEAR(power_of(twice, "AB").P[b], one.power().P[b], 1e-6 * one.power().P[b]);
      for (const int ell : {2, 4, 6}) {
        const double auto_var = power_multipole(one.power(), ell, MultipolePart::var_gauss)[b];
        EXPECT_NEAR(power_multipole(power_of(twice, "AB"), ell)[b], power_multipole(one.power(), ell)[b],
                    1e-6 * one.power().P[b]);
        EXPECT_NEAR(power_multipole(power_of(twice, "AB"), ell, MultipolePart::var_gauss)[b], auto_var, 1e-6 * auto_var);
      }
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace bispec
