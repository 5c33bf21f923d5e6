// `bispec combine` (docs/conventions.md: Realization suites): pairing and statistics against a hand computation, independence of the
// member order, every refusal, the HDF5 round trip, the shape sets on a real binning, their tables,
// the option parser and the whole subcommand on one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bispec/cli/combine_options.hpp"
#include "bispec/cli/shapes_options.hpp"
#include "bispec/cli/options.hpp"
#include "bispec/combine/combined.hpp"
#include "bispec/combine/run_combine.hpp"
#include "bispec/combine/run_shapes.hpp"
#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/error.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/shells/binning.hpp"
#include "error_of.hpp"
#include "temp_dir_test.hpp"
#include "triangle_rows_check.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;
using testing::error_of;
using Members = std::vector<std::pair<std::string, Measurement>>;

constexpr double kPi = 3.14159265358979323846;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A member with two triangle rows and two P bins; row 0 carries `b0`, row 1 carries 10 b0; P bin 0
// carries `p0` and bin 1 carries 100 p0; Q = B / 10.
Measurement member(long long seed, double fnl, double b0, double p0) {
  Measurement m;
  m.box_size = 100;
  m.ngrid = 16;
  m.n_particles = 4096;
  m.mas = "cic";
  m.dk = 3;
  const double kf = 2 * kPi / 100, width = 3 * kf;
  m.kmin = width / 2;
  m.kmax = m.kmin + 2 * width;
  m.shot_noise_mode = "none";
  m.redshift = 1;
  m.input = "snap";
  m.version = "test";
  m.fnl = fnl;
  m.seed = seed;
  PowerSpectrumTable& p = m.power();
  p.k_lo = {m.kmin, m.kmin + width};
  p.k_hi = {m.kmin + width, m.kmin + 2 * width};
  p.k_center = {width, 2 * width};
  p.k_eff = {1.01 * width, 2.01 * width};
  p.P = {p0, 100 * p0};
  p.n_modes = {18, 90};
  BispectrumTable& t = m.bispectrum();
  t.i1 = {0, 0};
  t.i2 = {0, 1};
  t.i3 = {0, 1};
  t.k1 = {width, width};
  t.k2 = {width, 2 * width};
  t.k3 = {width, 2 * width};
  t.k1_eff = {1.1 * width, 1.1 * width};
  t.k2_eff = {1.1 * width, 2.05 * width};
  t.k3_eff = {1.1 * width, 2.05 * width};
  t.cos12_eff = {-0.45, -0.2};
  t.ntri = {100, 400};
  t.B = {b0, 10 * b0};
  t.B_shot = {0, 0};
  t.Q = {b0 / 10, b0};
  t.P_k1 = t.P_k2 = t.P_k3 = {1, 1};
  t.var_gauss = {1, 1};
  return m;
}

// Three seeds, fNL = 0, +100, −100. Row 0 of B (and P bin 0):
//   G: 1, 2, 3      +: 2, 3, 6      −: 0.5, 1, 1
// so ratio = 2, 1.5, 2; diff = 1, 1, 3; even = 0.25, 0, 0.5.
Members three_realizations() {
  const double g[] = {1, 2, 3}, plus[] = {2, 3, 6}, minus[] = {0.5, 1, 1};
  Members members;
  for (int r = 0; r < 3; ++r) {
    const long long seed = 10 * (r + 1);
    members.emplace_back("g" + std::to_string(seed) + ".h5", member(seed, 0, g[r], g[r]));
    members.emplace_back("p" + std::to_string(seed) + ".h5", member(seed, 100, plus[r], plus[r]));
    members.emplace_back("m" + std::to_string(seed) + ".h5", member(seed, -100, minus[r], minus[r]));
  }
  return members;
}

TEST(CombineMembers, StatisticsMatchAHandComputation) {
  const CombinedMeasurement c = combine_members(three_realizations());
  EXPECT_EQ(c.n_realizations, 3);
  EXPECT_EQ(c.fnl, 100);
  EXPECT_EQ(c.redshift, 1);
  EXPECT_EQ(c.seeds, (std::vector<long long>{10, 20, 30}));
  EXPECT_TRUE(c.has_minus);
  const CombinedBispectrum& b = c.bispectrum;
  ASSERT_EQ(b.size(), 2u);
  // B_G: 1, 2, 3 → mean 2, sample variance 1, error 1/√3.
  EXPECT_NEAR(b.B_G.mean[0], 2, 1e-14);
  EXPECT_NEAR(b.B_G.err[0], 1 / std::sqrt(3.0), 1e-14);
  // B_NG: 2, 3, 6 → mean 11/3, variance ((5/3)² + (2/3)² + (7/3)²)/2 = 13/3, error √(13/9).
  EXPECT_NEAR(b.B_NG.mean[0], 11.0 / 3, 1e-14);
  EXPECT_NEAR(b.B_NG.err[0], std::sqrt(13.0 / 9), 1e-14);
  // ratio: 2, 1.5, 2 → mean 11/6, variance 1/12, error 1/6.
  EXPECT_NEAR(b.ratio.mean[0], 11.0 / 6, 1e-14);
  EXPECT_NEAR(b.ratio.err[0], 1.0 / 6, 1e-14);
  // diff: 1, 1, 3 → mean 5/3, variance 4/3, error 2/3.
  EXPECT_NEAR(b.diff.mean[0], 5.0 / 3, 1e-14);
  EXPECT_NEAR(b.diff.err[0], 2.0 / 3, 1e-14);
  // even: 0.25, 0, 0.5 → mean 0.25, variance 1/16, error 1/√48.
  EXPECT_NEAR(b.even.mean[0], 0.25, 1e-14);
  EXPECT_NEAR(b.even.err[0], 1 / std::sqrt(48.0), 1e-14);
  // Q_G = B_G / 10.
  EXPECT_NEAR(b.Q_G.mean[0], 0.2, 1e-14);
  EXPECT_NEAR(b.Q_G.err[0], 0.1 / std::sqrt(3.0), 1e-14);
  // Row 1 is row 0 times 10: ratios unchanged, the rest scaled.
  EXPECT_NEAR(b.ratio.mean[1], 11.0 / 6, 1e-14);
  EXPECT_NEAR(b.diff.mean[1], 50.0 / 3, 1e-13);
  EXPECT_NEAR(b.even.err[1], 10 / std::sqrt(48.0), 1e-13);
  // Row columns from the members.
  EXPECT_EQ(b.i2, (std::vector<int>{0, 1}));
  EXPECT_EQ(b.ntri, (std::vector<std::int64_t>{100, 400}));
  EXPECT_EQ(b.cos12_eff[1], -0.2);

  const CombinedPower& p = c.power;
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p.P_G.mean[0], 2, 1e-14);
  EXPECT_NEAR(p.P_G.err[0], 1 / std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(p.P_NG.mean[1], 1100.0 / 3, 1e-11);
  EXPECT_NEAR(p.ratio.mean[1], 11.0 / 6, 1e-14);
  EXPECT_NEAR(p.ratio.err[1], 1.0 / 6, 1e-14);
  EXPECT_NEAR(p.diff.err[0], 2.0 / 3, 1e-14);
  EXPECT_NEAR(p.even.mean[0], 0.25, 1e-14);
  EXPECT_EQ(p.n_modes, (std::vector<std::int64_t>{18, 90}));
  // Members ordered by seed, then G, +f, −f.
  EXPECT_EQ(c.inputs, (std::vector<std::string>{"g10.h5", "p10.h5", "m10.h5", "g20.h5", "p20.h5", "m20.h5",
                                                "g30.h5", "p30.h5", "m30.h5"}));
}

TEST(CombineMembers, WithoutMinusMembersThereIsNoEvenPart) {
  Members members = three_realizations();
  members.erase(
      std::remove_if(members.begin(), members.end(), [](const auto& m) { return *m.second.fnl < 0; }),
      members.end());
  const CombinedMeasurement c = combine_members(members);
  EXPECT_FALSE(c.has_minus);
  EXPECT_TRUE(c.bispectrum.even.mean.empty());
  EXPECT_TRUE(c.power.even.mean.empty());
  EXPECT_NEAR(c.bispectrum.diff.err[0], 2.0 / 3, 1e-14);
  EXPECT_EQ(c.inputs.size(), 6u);
}

TEST(CombineMembers, OneRealizationHasNaNErrors) {
  const Members members = {{"g.h5", member(5, 0, 2, 3)}, {"p.h5", member(5, 50, 3, 6)}};
  const CombinedMeasurement c = combine_members(members);
  EXPECT_EQ(c.n_realizations, 1);
  EXPECT_EQ(c.fnl, 50);
  EXPECT_EQ(c.bispectrum.ratio.mean[0], 1.5);
  EXPECT_EQ(c.power.diff.mean[0], 3);
  EXPECT_TRUE(std::isnan(c.bispectrum.ratio.err[0]));
  EXPECT_TRUE(std::isnan(c.power.P_G.err[1]));
}

void expect_same(const MeanAndError& a, const MeanAndError& b) {
  // Bitwise, NaN included: the sums run over the same members in the same order.
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.mean[i], &b.mean[i], sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.err[i], &b.err[i], sizeof(double)), 0);
  }
}

void expect_same(const CombinedMeasurement& a, const CombinedMeasurement& b) {
  EXPECT_EQ(a.n_realizations, b.n_realizations);
  EXPECT_EQ(a.fnl, b.fnl);
  EXPECT_EQ(a.redshift, b.redshift);
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.has_ng, b.has_ng);
  EXPECT_EQ(a.has_minus, b.has_minus);
  EXPECT_EQ(a.box_size, b.box_size);
  EXPECT_EQ(a.n_particles, b.n_particles);
  EXPECT_EQ(a.provenance.made_by, b.provenance.made_by);
  EXPECT_EQ(a.ngrid, b.ngrid);
  EXPECT_EQ(a.dk, b.dk);
  EXPECT_EQ(a.kmin, b.kmin);
  EXPECT_EQ(a.kmax, b.kmax);
  EXPECT_EQ(a.mas, b.mas);
  EXPECT_EQ(a.interlacing, b.interlacing);
  EXPECT_EQ(a.inputs, b.inputs);
  const CombinedBispectrum &x = a.bispectrum, &y = b.bispectrum;
  testing::expect_same_triangle_rows(x, y);
  using Stats = std::vector<std::pair<const MeanAndError*, const MeanAndError*>>;
  for (const auto& [u, v] : Stats{{&x.B_G, &y.B_G},
                                  {&x.B_NG, &y.B_NG},
                                  {&x.Q_G, &y.Q_G},
                                  {&x.ratio, &y.ratio},
                                  {&x.diff, &y.diff},
                                  {&x.even, &y.even}})
    expect_same(*u, *v);
  const CombinedPower &p = a.power, &q = b.power;
  EXPECT_EQ(p.k_lo, q.k_lo);
  EXPECT_EQ(p.k_hi, q.k_hi);
  EXPECT_EQ(p.k_center, q.k_center);
  EXPECT_EQ(p.k_eff, q.k_eff);
  EXPECT_EQ(p.n_modes, q.n_modes);
  for (const auto& [u, v] : Stats{{&p.P_G, &q.P_G},
                                  {&p.P_NG, &q.P_NG},
                                  {&p.ratio, &q.ratio},
                                  {&p.diff, &q.diff},
                                  {&p.even, &q.even}})
    expect_same(*u, *v);
  EXPECT_EQ(a.los, b.los);
  for (const auto& [u, v] :
       {std::pair{&x.multipoles, &y.multipoles}, std::pair{&p.multipoles, &q.multipoles}}) {
    ASSERT_EQ(u->size(), v->size());
    for (std::size_t k = 0; k < u->size(); ++k) {
      EXPECT_EQ((*u)[k].name, (*v)[k].name);
      for (const auto& [s, t] : Stats{{&(*u)[k].G, &(*v)[k].G},
                                      {&(*u)[k].NG, &(*v)[k].NG},
                                      {&(*u)[k].diff, &(*v)[k].diff},
                                      {&(*u)[k].even, &(*v)[k].even}})
        expect_same(*s, *t);
    }
  }
}

TEST(CombineMembers, ResultDoesNotDependOnTheOrderOfTheFiles) {
  // Values that do not sum exactly in floating point, so that a different order would show.
  Members members;
  for (long long seed : {7, 3, 11, 5}) {
    const double x = 1 + 0.1 * static_cast<double>(seed) + 1e-7 / static_cast<double>(seed);
    members.emplace_back("g" + std::to_string(seed), member(seed, 0, x, 3 * x));
    members.emplace_back("p" + std::to_string(seed), member(seed, 20, x * 1.3 + 0.01, 3.1 * x));
    members.emplace_back("m" + std::to_string(seed), member(seed, -20, x * 0.7, 2.9 * x));
  }
  const CombinedMeasurement reference = combine_members(members);
  EXPECT_EQ(reference.seeds, (std::vector<long long>{3, 5, 7, 11}));
  Members shuffled = members;
  std::reverse(shuffled.begin(), shuffled.end());
  expect_same(combine_members(shuffled), reference);
  std::rotate(shuffled.begin(), shuffled.begin() + 4, shuffled.end());
  std::swap(shuffled[0], shuffled[7]);
  expect_same(combine_members(shuffled), reference);
}

std::vector<std::string> lines_of(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The Error combining `members` raises: it must name `file` and say `what`.
void expect_refused(const Members& members, const std::string& file, const std::string& what) {
  const Error e = error_of([&] { combine_members(members); });
  EXPECT_EQ(e.where(), file) << e.message();
  EXPECT_TRUE(contains(e.what(), what)) << e.message();
  EXPECT_EQ(e.message().find('\n'), std::string::npos) << e.message();
}

TEST(CombineMembers, RefusesMembersWithoutLabels) {
  Members members = three_realizations();
  members[4].second.fnl.reset();
  expect_refused(members, "p20.h5", "no fnl");
  members = three_realizations();
  members[6].second.seed.reset();
  expect_refused(members, "g30.h5", "no seed");
}

TEST(CombineMembers, RefusesCrossSpectraOfSeveralInputs) {
  Members members = three_realizations();
  members[3].second.inputs.resize(2);  // g20.h5 measured with --input2
  expect_refused(members, "g20.h5", "several inputs");
}

TEST(CombineMembers, RefusesMoreThanOneNonzeroFnl) {
  Members members = three_realizations();
  members[7].second.fnl = 50;  // p30.h5, the last by name
  expect_refused(members, "p30.h5", "fnl = 50");
  // −f and +f are one |fNL|; −50 next to +100 is not. The odd one is named even when it comes
  // first by name.
  members = three_realizations();
  members[2].second.fnl = -50;  // m10.h5
  expect_refused(members, "m10.h5", "fnl = -50");
  // A tie: the first by name (m10.h5, |fnl| 100) sets f; g10 stays Gaussian.
  members = {
      {"m10.h5", member(10, -100, 1, 1)}, {"p10.h5", member(10, 30, 1, 1)}, {"g10.h5", member(10, 0, 1, 1)}};
  expect_refused(members, "p10.h5", "fnl = 30");
}

// Gaussian only: row 0 of B (and P bin 0) is 1, 2, 4 over three seeds, so the mean is 7/3 and the
// error on the mean sqrt(var/3), var = sum (x - 7/3)^2 / 2 = 7/3.
TEST(CombineMembers, AGaussianOnlySetHasMeansAndNoRatios) {
  const Members members = {{"c.h5", member(30, 0, 4, 4)}, {"a.h5", member(10, 0, 1, 1)}, {"b.h5", member(20, 0, 2, 2)}};
  const CombinedMeasurement c = combine_members(members);
  EXPECT_FALSE(c.has_ng);
  EXPECT_FALSE(c.has_minus);
  EXPECT_EQ(c.fnl, 0);
  EXPECT_EQ(c.n_realizations, 3);
  EXPECT_EQ(c.seeds, (std::vector<long long>{10, 20, 30}));
  EXPECT_EQ(c.inputs, (std::vector<std::string>{"a.h5", "b.h5", "c.h5"}));
  EXPECT_NEAR(c.bispectrum.B_G.mean[0], 7.0 / 3, 1e-14);
  EXPECT_NEAR(c.bispectrum.B_G.err[0], std::sqrt(7.0 / 9), 1e-14);
  EXPECT_NEAR(c.bispectrum.B_G.mean[1], 70.0 / 3, 1e-13);  // row 1 carries 10 b0
  EXPECT_NEAR(c.bispectrum.Q_G.mean[0], 7.0 / 30, 1e-14);
  EXPECT_NEAR(c.power.P_G.mean[1], 700.0 / 3, 1e-12);  // bin 1 carries 100 p0
  EXPECT_NEAR(c.power.P_G.err[0], std::sqrt(7.0 / 9), 1e-14);
  for (const MeanAndError* absent : {&c.bispectrum.B_NG, &c.bispectrum.ratio, &c.bispectrum.diff, &c.power.P_NG,
                                     &c.power.ratio, &c.power.diff})
    EXPECT_TRUE(absent->mean.empty());
  EXPECT_EQ(c.n_particles, 4096u);
}

TEST(CombineMembers, UnlabelledMembersAndASingleFileAreGaussianOnly) {
  // Snapshots from elsewhere carry neither fnl nor seed: ordered by file name, no seeds recorded.
  Members members = {{"b.h5", member(1, 0, 2, 2)}, {"a.h5", member(2, 0, 1, 1)}};
  for (auto& [name, m] : members) m.fnl.reset(), m.seed.reset();
  members[0].second.provenance.made_by = members[1].second.provenance.made_by = "Gadget-4 N-body";
  const CombinedMeasurement c = combine_members(members);
  EXPECT_FALSE(c.has_ng);
  EXPECT_TRUE(c.seeds.empty());
  EXPECT_EQ(c.inputs, (std::vector<std::string>{"a.h5", "b.h5"}));
  EXPECT_NEAR(c.bispectrum.B_G.mean[0], 1.5, 1e-15);
  EXPECT_NEAR(c.bispectrum.B_G.err[0], 0.5, 1e-15);
  EXPECT_EQ(c.provenance.made_by, "Gadget-4 N-body");
  // Members made differently are combined, and the provenance says so.
  members[0].second.provenance.made_by = "2LPT";
  EXPECT_EQ(combine_members(members).provenance.made_by, "mixed");

  const CombinedMeasurement one = combine_members({{"only.h5", member(7, 0, 3, 5)}});
  EXPECT_EQ(one.n_realizations, 1);
  EXPECT_EQ(one.seeds, (std::vector<long long>{7}));
  EXPECT_EQ(one.bispectrum.B_G.mean[0], 3);
  EXPECT_EQ(one.power.P_G.mean[0], 5);
  EXPECT_TRUE(std::isnan(one.bispectrum.B_G.err[0]));
}

TEST(CombineMembers, AGaussianOnlySetRefusesOneSeedTwice) {
  const Members members = {{"b.h5", member(1, 0, 1, 1)}, {"a.h5", member(1, 0, 2, 2)}};
  expect_refused(members, "b.h5", "seed 1 is also in a.h5");
}

TEST(CombineMembers, RefusesADuplicateSeedAndFnl) {
  Members members = three_realizations();
  members.emplace_back("z_copy.h5", member(20, 100, 1, 1));
  expect_refused(members, "z_copy.h5", "also in p20.h5");
  // The same file given twice.
  members = three_realizations();
  members.push_back(members[0]);
  expect_refused(members, "g10.h5", "also in g10.h5");
}

TEST(CombineMembers, RefusesASeedLackingAMember) {
  Members members = three_realizations();
  members.erase(members.begin() + 3);  // g20.h5
  expect_refused(members, "p20.h5", "seed 20 has no Gaussian member");
  members = three_realizations();
  members.erase(members.begin() + 7);  // p30.h5
  expect_refused(members, "g30.h5", "seed 30 has no member with fnl = +100");
  members = three_realizations();
  members.erase(members.begin() + 5);  // m20.h5, while seeds 10 and 30 have one
  expect_refused(members, "g20.h5", "seed 20 has no member with fnl = -100");
  // A seed with only a −f partner has no +f member either.
  members = {{"g.h5", member(1, 0, 1, 1)}, {"m.h5", member(1, -100, 1, 1)}};
  expect_refused(members, "g.h5", "no member with fnl = +100");
}

TEST(CombineMembers, RefusesMismatchedMembers) {
  struct Case {
    const char* what;
    void (*spoil)(Measurement&);
  };
  const Case cases[] = {
      {"ngrid", [](Measurement& m) { m.ngrid = 32; }},
      {"box_size", [](Measurement& m) { m.box_size *= 1 + 1e-6; }},
      {"redshift", [](Measurement& m) { m.redshift = 0; }},
      {"dk", [](Measurement& m) { m.dk = 2; }},
      {"kmin", [](Measurement& m) { m.kmin *= 1.01; }},
      {"kmax", [](Measurement& m) { m.kmax *= 1.01; }},
      {"mas", [](Measurement& m) { m.mas = "tsc"; }},
      {"interlacing", [](Measurement& m) { m.interlacing = true; }},
      {"triangle rows", [](Measurement& m) { m.bispectrum().i3[1] = 2; }},
      {"number of triangle rows",
       [](Measurement& m) {
         BispectrumTable& t = m.bispectrum();
         for (auto* column : {&t.i1, &t.i2, &t.i3}) column->pop_back();
         for (auto* column : {&t.k1, &t.k2, &t.k3, &t.k1_eff, &t.k2_eff, &t.k3_eff, &t.cos12_eff, &t.B,
                              &t.B_shot, &t.Q, &t.P_k1, &t.P_k2, &t.P_k3, &t.var_gauss})
           column->pop_back();
         t.ntri.pop_back();
       }},
      {"number of P bins",
       [](Measurement& m) {
         PowerSpectrumTable& p = m.power();
         for (auto* column : {&p.k_lo, &p.k_hi, &p.k_center, &p.k_eff, &p.P}) column->push_back(1);
         p.n_modes.push_back(1);
       }},
      {"P bins", [](Measurement& m) { m.power().k_hi[1] *= 1.001; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Members members = three_realizations();
    c.spoil(members[8].second);  // m30.h5: the reference is g10.h5
    expect_refused(members, "m30.h5", c.what);
    const Error e = error_of([&] { combine_members(members); });
    if (std::string(c.what) != "triangle rows" && std::string(c.what) != "P bins") {
      EXPECT_TRUE(contains(e.what(), "differs from")) << e.message();
    }
    EXPECT_TRUE(contains(e.what(), "g10.h5")) << e.message();
  }
  // Round-off in the doubles is not a mismatch.
  Members members = three_realizations();
  members[8].second.box_size *= 1 + 1e-13;
  members[8].second.redshift += 1e-15;
  EXPECT_NO_THROW(combine_members(members));
}

TEST(CombineMembers, RefusesAnEmptyList) {
  const Error e = error_of([] { combine_members({}); });
  EXPECT_TRUE(contains(e.message(), "no member files"));
}

class CombineFilesTest : public testing::TempDirTest {
 protected:
  CombineFilesTest() : TempDirTest("bispec_combine") {}
  bool exists(const std::string& name) const { return fs::exists(path(name)); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // Writes the members of three_realizations() into the folder; returns their paths.
  std::vector<std::string> write_members() const {
    std::vector<std::string> paths;
    for (const auto& [name, m] : three_realizations()) {
      paths.push_back(path(name));
      write_measurement_hdf5(m, paths.back(), false);
    }
    return paths;
  }
};

TEST_F(CombineFilesTest, Hdf5RoundTrip) {
  const CombinedMeasurement c = combine_members(three_realizations());
  write_combined_hdf5(c, path("c.h5"), false);
  CombinedMeasurement back = read_combined_hdf5(path("c.h5"));
  EXPECT_EQ(back.version, c.version);
  expect_same(back, c);
  // Without −f members the even columns are absent.
  Members members = three_realizations();
  members.erase(
      std::remove_if(members.begin(), members.end(), [](const auto& m) { return *m.second.fnl < 0; }),
      members.end());
  const CombinedMeasurement two = combine_members(members);
  write_combined_hdf5(two, path("c2.h5"), false);
  back = read_combined_hdf5(path("c2.h5"));
  EXPECT_FALSE(back.has_minus);
  expect_same(back, two);
  // Existing output refused without overwrite, replaced with it.
  const Error e = error_of([&] { write_combined_hdf5(c, path("c2.h5"), false); });
  EXPECT_EQ(e.where(), path("c2.h5"));
  write_combined_hdf5(c, path("c2.h5"), true);
  EXPECT_TRUE(read_combined_hdf5(path("c2.h5")).has_minus);
  EXPECT_EQ(listing(), (std::vector<std::string>{"c.h5", "c2.h5"}));
}

// The members of three_realizations() measured with multipoles about x: B2_1 = 3 B,
// B2_1_shot = 1, P2 = −2 P.
Members three_realizations_with_multipoles() {
  Members members = three_realizations();
  for (auto& [name, m] : members) {
    m.los = "x";
    for (const double b : m.bispectrum().B) {
      m.bispectrum().multipoles["B2_1"].push_back(3 * b);
      m.bispectrum().multipoles["B2_1_shot"].push_back(1);
    }
    for (const double p : m.power().P) m.power().multipoles["P2"].push_back(-2 * p);
  }
  return members;
}

// Row 0 of B2_1: G 3, 6, 9; + 6, 9, 18; − 1.5, 3, 3 (three times B's of three_realizations()).
TEST(CombineMembers, MultipolesAreCombinedLikeBWithoutARatio) {
  const CombinedMeasurement c = combine_members(three_realizations_with_multipoles());
  EXPECT_EQ(c.los, "x");
  const CombinedBispectrum& b = c.bispectrum;
  ASSERT_EQ(b.multipoles.size(), 2u);
  EXPECT_EQ(b.multipoles[0].name, "B2_1");
  EXPECT_EQ(b.multipoles[1].name, "B2_1_shot");
  const CombinedColumn& b2 = b.multipoles[0];
  EXPECT_NEAR(b2.G.mean[0], 6, 1e-13);                // mean of 3, 6, 9
  EXPECT_NEAR(b2.G.err[0], std::sqrt(3.0), 1e-13);    // sample std 3, over sqrt(3)
  EXPECT_NEAR(b2.NG.mean[0], 11, 1e-13);              // 6, 9, 18
  EXPECT_NEAR(b2.NG.err[0], std::sqrt(13.0), 1e-13);  // 3 sqrt(13/9)
  EXPECT_NEAR(b2.diff.mean[0], 5, 1e-13);             // 3, 3, 9
  EXPECT_NEAR(b2.diff.err[0], 2, 1e-13);              // 3 (2/3)
  EXPECT_NEAR(b2.even.mean[0], 0.75, 1e-13);          // 0.75, 0, 1.5
  EXPECT_NEAR(b2.even.err[0], 3 / std::sqrt(48.0), 1e-13);
  EXPECT_NEAR(b2.G.mean[1], 60, 1e-12);  // row 1 is ten times row 0
  EXPECT_EQ(b.multipoles[1].G.mean, (std::vector<double>{1, 1}));
  EXPECT_EQ(b.multipoles[1].G.err, (std::vector<double>{0, 0}));
  ASSERT_EQ(c.power.multipoles.size(), 1u);
  const CombinedColumn& p2 = c.power.multipoles[0];
  EXPECT_EQ(p2.name, "P2");
  EXPECT_NEAR(p2.G.mean[0], -4, 1e-13);
  EXPECT_NEAR(p2.G.err[0], 2 / std::sqrt(3.0), 1e-13);
  EXPECT_NEAR(p2.diff.mean[1], -1000.0 / 3, 1e-10);
  // Without multipoles there are none.
  EXPECT_TRUE(combine_members(three_realizations()).bispectrum.multipoles.empty());
}

TEST(CombineMembers, RefusesMembersWithDifferentMultipolesOrLineOfSight) {
  Members members = three_realizations_with_multipoles();
  members[4].second.bispectrum().multipoles.at("B2_1").clear();  // p20.h5 measured without ell = 2 on that leg
  Error e = error_of([&] { combine_members(members); });
  EXPECT_EQ(e.where(), "p20.h5");
  EXPECT_TRUE(contains(e.message(), "B2_1")) << e.message();
  members = three_realizations_with_multipoles();
  members[0].second.power().multipoles.at("P2").clear();  // g10.h5 lacks it: the others are named against it
  e = error_of([&] { combine_members(members); });
  EXPECT_EQ(e.where(), "g10.h5");
  members = three_realizations_with_multipoles();
  members[7].second.los = "z";
  e = error_of([&] { combine_members(members); });
  EXPECT_EQ(e.where(), "p30.h5");
  EXPECT_TRUE(contains(e.message(), "line of sight")) << e.message();
}

// Members written as files and read back keep their multipoles; the combined file and its shape-set
// table carry them, and a measurement's own table lists them after B's columns.
TEST_F(CombineFilesTest, MultipolesThroughFilesAndShapeSetTables) {
  std::vector<std::pair<std::string, Measurement>> read;
  for (const auto& [name, m] : three_realizations_with_multipoles()) {
    write_measurement_hdf5(m, path(name), false);
    read.emplace_back(name, read_measurement_hdf5(path(name)));
  }
  const CombinedMeasurement c = combine_members(read);
  expect_same(c, combine_members(three_realizations_with_multipoles()));
  write_combined_hdf5(c, path("c.h5"), false);
  expect_same(read_combined_hdf5(path("c.h5")), c);

  const ShapeSet set = equilateral_set(c);
  ASSERT_EQ(set.rows.size(), 1u);  // row {0,0,0}
  write_shape_set_text(c, set, path("c.equilateral.txt"), "c.equilateral.txt");
  std::string columns, los;
  std::vector<double> row;
  for (const auto& line : lines_of(path("c.equilateral.txt"))) {
    if (line.rfind("# columns:", 0) == 0) columns = line;
    if (line.rfind("# los = ", 0) == 0) los = line.substr(8);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    row.assign(std::istream_iterator<double>(in), std::istream_iterator<double>());
  }
  EXPECT_EQ(los, "x");
  const std::string multipole_columns =
      " B2_1_G_mean B2_1_G_err B2_1_NG_mean B2_1_NG_err B2_1_diff_mean B2_1_diff_err B2_1_even_mean "
      "B2_1_even_err"
      " B2_1_shot_G_mean B2_1_shot_G_err B2_1_shot_NG_mean B2_1_shot_NG_err B2_1_shot_diff_mean"
      " B2_1_shot_diff_err B2_1_shot_even_mean B2_1_shot_even_err";
  EXPECT_EQ(columns,
            "# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B_G_mean B_G_err B_NG_mean "
            "B_NG_err Q_G_mean Q_G_err ratio_mean ratio_err diff_mean diff_err even_mean even_err" +
                multipole_columns);
  ASSERT_EQ(row.size(), 11u + 12u + 16u);
  EXPECT_NEAR(row[23], 6, 1e-9);     // B2_1_G_mean
  EXPECT_NEAR(row[25], 11, 1e-9);    // B2_1_NG_mean
  EXPECT_NEAR(row[27], 5, 1e-9);     // B2_1_diff_mean
  EXPECT_NEAR(row[29], 0.75, 1e-9);  // B2_1_even_mean
  EXPECT_NEAR(row[31], 1, 1e-9);     // B2_1_shot_G_mean

  const Measurement& one = read.front().second;
  write_shape_set_text(one, equilateral_set(one), path("one.equilateral.txt"), "one.equilateral.txt");
  columns.clear();
  for (const auto& line : lines_of(path("one.equilateral.txt"))) {
    if (line.rfind("# columns:", 0) == 0) columns = line;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    row.assign(std::istream_iterator<double>(in), std::istream_iterator<double>());
  }
  EXPECT_EQ(columns,
            "# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P_k1 P_k2 P_k3 var_gauss "
            "B_err_gauss B2_1 B2_1_shot");
  ASSERT_EQ(row.size(), 21u);
  EXPECT_EQ(row[19], 3);  // 3 B of g10.h5's row 0 (B = 1)
  EXPECT_EQ(row[20], 1);
}

TEST_F(CombineFilesTest, GaussianOnlyRoundTripAndTableHaveNoRatioColumns) {
  Members members = {{"a.h5", member(10, 0, 1, 1)}, {"b.h5", member(20, 0, 3, 3)}};
  for (auto& [name, m] : members) m.provenance.made_by = "2LPT";
  const CombinedMeasurement c = combine_members(members);
  write_combined_hdf5(c, path("g.h5"), false);
  const CombinedMeasurement back = read_combined_hdf5(path("g.h5"));
  EXPECT_FALSE(back.has_ng);
  EXPECT_EQ(back.provenance.made_by, "2LPT");
  expect_same(back, c);

  const ShapeSet set = equilateral_set(c);
  ASSERT_EQ(set.rows.size(), 1u);  // row {0,0,0}
  write_shape_set_text(c, set, path("g.equilateral.txt"), "g.equilateral.txt");
  std::string columns;
  std::vector<std::string> data;
  for (const auto& line : lines_of(path("g.equilateral.txt")))
    if (line.rfind("# columns:", 0) == 0)
      columns = line;
    else if (!line.empty() && line[0] != '#')
      data.push_back(line);
  EXPECT_EQ(columns,
            "# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B_G_mean B_G_err Q_G_mean Q_G_err");
  ASSERT_EQ(data.size(), 1u);
  std::istringstream in(data[0]);
  const std::vector<std::string> fields{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
  ASSERT_EQ(fields.size(), 15u);
  EXPECT_NEAR(std::stod(fields[11]), 2.0, 1e-9);  // B_G_mean of 1 and 3
  EXPECT_NEAR(std::stod(fields[12]), 1.0, 1e-9);  // B_G_err: std sqrt(2) / sqrt(2)
}

TEST_F(CombineFilesTest, ReadingAMeasurementFileAsCombinedNamesIt) {
  const std::string file = path("m.h5");
  write_measurement_hdf5(member(1, 0, 1, 1), file, false);
  const Error e = error_of([&] { read_combined_hdf5(file); });
  EXPECT_EQ(e.where(), file);
}

// Rows of a real binning (docs/conventions.md: Shells and Triangles: 64³, L = 600 Mpc/h, Δk = 3 k_f, default kmin and kmax), with
// effective sides a little above the centres, as for real shells.
CombinedMeasurement on_real_binning(Binning& binning) {
  binning = make_binning(64, 600, 3, 0, 0, false);
  const double kf = binning.kf();
  CombinedMeasurement c;
  c.n_realizations = 2;
  c.fnl = 100;
  c.seeds = {1, 2};
  c.box_size = 600;
  c.ngrid = 64;
  c.dk = 3;
  c.kmin = binning.lo(0) * kf;
  c.kmax = binning.kmax();
  c.mas = "cic";
  c.version = "test";
  CombinedBispectrum& b = c.bispectrum;
  const std::vector<Triangle> triangles = make_triangles(binning, false);
  // Reversed, so that the sets must sort their rows themselves.
  for (auto t = triangles.rbegin(); t != triangles.rend(); ++t) {
    b.i1.push_back(t->i), b.i2.push_back(t->j), b.i3.push_back(t->l);
    b.k1.push_back(binning.center(t->i) * kf);
    b.k2.push_back(binning.center(t->j) * kf);
    b.k3.push_back(binning.center(t->l) * kf);
    b.k1_eff.push_back((binning.center(t->i) + 0.1) * kf);
    b.k2_eff.push_back((binning.center(t->j) + 0.2) * kf);
    b.k3_eff.push_back((binning.center(t->l) + 0.3) * kf);
    b.cos12_eff.push_back(0);
    b.ntri.push_back(1000 + static_cast<std::int64_t>(b.ntri.size()));
  }
  for (MeanAndError* stat : {&b.B_G, &b.B_NG, &b.Q_G, &b.ratio, &b.diff}) {
    stat->mean.assign(b.size(), 1.5);
    stat->err.assign(b.size(), 0.5);
  }
  CombinedPower& p = c.power;
  for (int bin = 0; bin < binning.n_power; ++bin) {
    p.k_lo.push_back(binning.lo(bin) * kf);
    p.k_hi.push_back(binning.hi(bin) * kf);
    p.k_center.push_back(binning.center(bin) * kf);
    p.k_eff.push_back(binning.center(bin) * kf);
    p.n_modes.push_back(1);
  }
  for (MeanAndError* stat : {&p.P_G, &p.P_NG, &p.ratio, &p.diff}) {
    stat->mean.assign(p.size(), 1);
    stat->err.assign(p.size(), 0);
  }
  return c;
}

using Bins = std::tuple<int, int, int>;
std::vector<Bins> bins_of(const CombinedMeasurement& c, const ShapeSet& set) {
  std::vector<Bins> bins;
  for (const std::size_t r : set.rows)
    bins.emplace_back(c.bispectrum.i1[r], c.bispectrum.i2[r], c.bispectrum.i3[r]);
  return bins;
}

TEST(ShapeSets, EquilateralIsoscelesSqueezedOnARealBinning) {
  Binning binning;
  const CombinedMeasurement c = on_real_binning(binning);
  const int n = binning.n_bispec;
  ASSERT_GE(n, 6);  // enough bins for isosceles rows up to b = 2

  std::vector<Bins> expected;
  for (int b = 0; b < n; ++b) expected.emplace_back(b, b, b);
  EXPECT_EQ(bins_of(c, equilateral_set(c)), expected);

  // Default kmin: centres (b+1)Δk, so B(2k,2k,k) is {b, 2b+1, 2b+1}.
  expected.clear();
  for (int b = 0; 2 * b + 1 < n; ++b) expected.emplace_back(b, 2 * b + 1, 2 * b + 1);
  const ShapeSet isosceles = isosceles_set(c);
  EXPECT_EQ(bins_of(c, isosceles), expected);
  for (const std::size_t r : isosceles.rows) EXPECT_NEAR(c.bispectrum.k2[r], 2 * c.bispectrum.k1[r], 1e-12);

  expected.clear();
  for (int b = 0; b < n; ++b) expected.emplace_back(0, b, b);
  EXPECT_EQ(bins_of(c, squeezed_set(c)), expected);

  // With kmin = 0 the centres are (b + 1/2)Δk and none is twice another.
  CombinedMeasurement shifted = c;
  const double width = 3 * binning.kf();
  shifted.kmin = 0;
  for (auto* column : {&shifted.bispectrum.k1, &shifted.bispectrum.k2, &shifted.bispectrum.k3})
    for (double& k : *column) k -= width / 2;
  const ShapeSet none = isosceles_set(shifted);
  EXPECT_TRUE(none.rows.empty());
  EXPECT_TRUE(contains(none.why_empty, "not dk/2")) << none.why_empty;
}

TEST(ShapeSets, GenericSetHoldsBothBinsOrderedByTheEffectiveAngle) {
  Binning binning;
  const CombinedMeasurement c = on_real_binning(binning);
  const double kf = binning.kf();
  // Δk = 3 k_f = 0.0314 h/Mpc, edges (b + 1/2)Δk: 0.094 is in bin 2 [0.0785, 0.110), 0.141 in bin 3.
  const ShapeSet set = generic_set(c, 0.094, 0.141, "generic1");
  const int bin1 = 2, bin2 = 3;
  ASSERT_LE(binning.lo(bin1) * kf, 0.094);
  ASSERT_LT(0.094, binning.hi(bin1) * kf);
  ASSERT_LE(binning.lo(bin2) * kf, 0.141);
  ASSERT_LT(0.141, binning.hi(bin2) * kf);
  EXPECT_TRUE(set.generic);
  ASSERT_EQ(set.theta.size(), set.rows.size());
  // Exactly the rows that hold both bins.
  std::set<std::size_t> expected;
  const CombinedBispectrum& b = c.bispectrum;
  for (std::size_t r = 0; r < b.size(); ++r) {
    std::multiset<int> bins = {b.i1[r], b.i2[r], b.i3[r]};
    if (bins.count(bin1) && bins.count(bin2)) expected.insert(r);
  }
  EXPECT_EQ(std::set<std::size_t>(set.rows.begin(), set.rows.end()), expected);
  EXPECT_EQ(set.rows.size(), expected.size());
  EXPECT_GE(set.rows.size(), 5u);
  EXPECT_TRUE(std::is_sorted(set.theta.begin(), set.theta.end()));
  // θ by hand for every row: legs of bins 2 and 3, the third leg closes the triangle.
  for (std::size_t n = 0; n < set.rows.size(); ++n) {
    const std::size_t r = set.rows[n];
    const int bins[] = {b.i1[r], b.i2[r], b.i3[r]};
    const double sides[] = {b.k1_eff[r], b.k2_eff[r], b.k3_eff[r]};
    double q1 = 0, q2 = 0, q3 = 0;
    // Rows are sorted i1 <= i2 <= i3 and the two bins differ, so each leg is found once, except
    // for the third leg that may share a bin with one of them.
    const int leg1 = static_cast<int>(std::find(bins, bins + 3, bin1) - bins);
    const int leg2 = static_cast<int>(std::find(bins, bins + 3, bin2) - bins);
    q1 = sides[leg1], q2 = sides[leg2], q3 = sides[3 - leg1 - leg2];
    const double cosine = (q3 * q3 - q1 * q1 - q2 * q2) / (2 * q1 * q2);
    EXPECT_NEAR(set.theta[n], std::acos(std::clamp(cosine, -1.0, 1.0)), 1e-12);
  }
  // A long third leg (bin 5) means nearly parallel legs, θ → 0; a short one (bin 1) nearly
  // antiparallel legs, θ → π (squeezed).
  const auto position = [&](int i, int j, int l) {
    const auto rows = bins_of(c, set);
    return std::find(rows.begin(), rows.end(), Bins{i, j, l}) - rows.begin();
  };
  EXPECT_LT(position(2, 3, 5), position(2, 3, 3));
  EXPECT_LT(position(2, 3, 3), position(1, 2, 3));
  EXPECT_LT(position(1, 2, 3), static_cast<std::ptrdiff_t>(set.rows.size()));

  // Both K in one bin: the rows holding that bin twice.
  const ShapeSet same = generic_set(c, 0.14, 0.12, "generic2");
  for (const Bins& bins : bins_of(c, same)) {
    const std::multiset<int> m = {std::get<0>(bins), std::get<1>(bins), std::get<2>(bins)};
    EXPECT_GE(m.count(3), 2u);
  }
  EXPECT_FALSE(same.rows.empty());

  // Beyond kmax, and below kmin: empty, saying why.
  const ShapeSet high = generic_set(c, 0.094, 5.0, "generic3");
  EXPECT_TRUE(high.rows.empty());
  EXPECT_TRUE(contains(high.why_empty, "kmax")) << high.why_empty;
  const ShapeSet low = generic_set(c, 0.001, 0.1, "generic4");
  EXPECT_TRUE(contains(low.why_empty, "kmin")) << low.why_empty;
}

TEST_F(CombineFilesTest, TablesHaveAHeaderAndOneLinePerRow) {
  Binning binning;
  const CombinedMeasurement c = on_real_binning(binning);
  EXPECT_EQ(shape_set_path("dir/out.h5", "squeezed"), "dir/out.squeezed.txt");
  EXPECT_EQ(shape_set_path("out.hdf5", "generic1"), "out.generic1.txt");
  EXPECT_EQ(shape_set_path("out", "isosceles"), "out.isosceles.txt");

  const ShapeSet set = generic_set(c, 0.094, 0.141, "generic1");
  write_shape_set_text(c, set, path("g.txt"), "g.txt");
  const auto lines = lines_of(path("g.txt"));
  std::vector<std::string> data;
  std::string columns;
  for (const auto& line : lines)
    if (line.rfind("# columns:", 0) == 0)
      columns = line;
    else if (!line.empty() && line[0] != '#')
      data.push_back(line);
  EXPECT_EQ(columns,
            "# columns: theta_eff theta_eff_over_pi i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri "
            "B_G_mean B_G_err B_NG_mean B_NG_err Q_G_mean Q_G_err ratio_mean ratio_err diff_mean diff_err");
  ASSERT_EQ(data.size(), set.rows.size());
  std::istringstream first(data.front());
  double theta = 0, over_pi = 0;
  int i1 = 0, i2 = 0, i3 = 0;
  first >> theta >> over_pi >> i1 >> i2 >> i3;
  EXPECT_NEAR(theta, set.theta.front(), 1e-9);
  EXPECT_NEAR(over_pi, set.theta.front() / kPi, 1e-9);
  EXPECT_EQ(i1, c.bispectrum.i1[set.rows.front()]);
  EXPECT_EQ(i3, c.bispectrum.i3[set.rows.front()]);
  std::istringstream count(data.front());
  EXPECT_EQ(std::distance(std::istream_iterator<std::string>(count), std::istream_iterator<std::string>()),
            23);

  const ShapeSet empty = generic_set(c, 0.094, 5.0, "generic3");
  write_shape_set_text(c, empty, path("e.txt"), "e.txt");
  const auto empty_lines = lines_of(path("e.txt"));
  for (const auto& line : empty_lines) EXPECT_EQ(line[0], '#') << line;
  EXPECT_TRUE(contains(empty_lines.back(), "# no rows:")) << empty_lines.back();
  EXPECT_TRUE(contains(empty_lines.back(), "kmax")) << empty_lines.back();
}

// The rows of on_real_binning() as one measurement, B = 100 i1 + 10 i2 + i3 so that every row is
// recognisable in a table, var_gauss = 4.
Measurement measurement_on_real_binning(Binning& binning) {
  const CombinedMeasurement c = on_real_binning(binning);
  Measurement m;
  m.box_size = c.box_size;
  m.ngrid = c.ngrid;
  m.n_particles = 64 * 64 * 64;
  m.mas = c.mas;
  m.dk = c.dk;
  m.kmin = c.kmin;
  m.kmax = c.kmax;
  m.shot_noise_mode = "none";
  m.input = "snap.hdf5";
  m.version = "test";
  m.provenance.made_by = "2LPT";
  static_cast<TriangleRows&>(m.bispectrum()) = c.bispectrum;
  BispectrumTable& b = m.bispectrum();
  for (std::size_t r = 0; r < b.i1.size(); ++r) {
    b.B.push_back(100.0 * b.i1[r] + 10.0 * b.i2[r] + b.i3[r]);
    b.B_shot.push_back(0);
    b.Q.push_back(0.5);
    b.P_k1.push_back(1), b.P_k2.push_back(2), b.P_k3.push_back(3);
    b.var_gauss.push_back(4);
  }
  PowerSpectrumTable& p = m.power();
  p.k_lo = c.power.k_lo, p.k_hi = c.power.k_hi, p.k_center = c.power.k_center, p.k_eff = c.power.k_eff;
  p.n_modes = c.power.n_modes;
  p.P.assign(p.k_lo.size(), 1.0);
  return m;
}

TEST_F(CombineFilesTest, OneMeasurementHasTheSameSetsAndItsOwnColumns) {
  Binning binning;
  const CombinedMeasurement c = on_real_binning(binning);
  const Measurement m = measurement_on_real_binning(binning);
  // The same rows as for the combined file, whose selection the tests above check by hand.
  const auto from_combined = shape_sets(c, paper_generic_pairs());
  const auto from_measurement = shape_sets(m, paper_generic_pairs());
  ASSERT_EQ(from_measurement.size(), 5u);
  for (std::size_t s = 0; s < from_combined.size(); ++s) {
    EXPECT_EQ(from_measurement[s].name, from_combined[s].name);
    EXPECT_EQ(from_measurement[s].rows, from_combined[s].rows) << from_combined[s].name;
    EXPECT_FALSE(from_measurement[s].rows.empty()) << from_combined[s].name;
  }

  const std::vector<std::string> notes = write_shape_set_tables(m, path("one.h5"), paper_generic_pairs(), false);
  ASSERT_EQ(notes.size(), 5u);
  EXPECT_TRUE(contains(notes[0], path("one.equilateral.txt"))) << notes[0];
  // Squeezed: x = k2_eff, B and its Gaussian error sqrt(var_gauss) per row.
  std::string columns, x_column;
  std::vector<std::vector<double>> rows;
  for (const auto& line : lines_of(path("one.squeezed.txt"))) {
    if (line.rfind("# columns:", 0) == 0) columns = line;
    if (line.rfind("# x_column = ", 0) == 0) x_column = line.substr(13);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    rows.emplace_back(std::istream_iterator<double>(in), std::istream_iterator<double>());
  }
  EXPECT_EQ(columns,
            "# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P_k1 P_k2 P_k3 var_gauss "
            "B_err_gauss");
  EXPECT_EQ(x_column, "k2_eff");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(binning.n_bispec));
  for (std::size_t n = 0; n < rows.size(); ++n) {
    ASSERT_EQ(rows[n].size(), 19u);
    EXPECT_EQ(rows[n][0], 0);
    EXPECT_EQ(rows[n][1], static_cast<double>(n));
    EXPECT_EQ(rows[n][11], 11.0 * static_cast<double>(n));  // B = 10 b + b for {0, b, b}
    EXPECT_EQ(rows[n][18], 2.0);                            // sqrt(4)
  }
  // The generic table says why its angles stop where they do, with the numbers of the binning.
  bool explained = false;
  for (const auto& line : lines_of(path("one.generic1.txt")))
    if (line.rfind("# theta_range = ", 0) == 0) explained = contains(line, "kmax") && contains(line, "pi");
  EXPECT_TRUE(explained);
  // Existing tables are kept without overwrite; nothing new appears.
  const auto before = listing();
  const Error e = error_of([&] { write_shape_set_tables(m, path("one.h5"), paper_generic_pairs(), false); });
  EXPECT_EQ(e.where(), path("one.equilateral.txt"));
  EXPECT_EQ(listing(), before);
}

TEST_F(CombineFilesTest, ShapesSubcommandReadsEitherKindOfFile) {
  Binning binning;
  write_measurement_hdf5(measurement_on_real_binning(binning), path("meas.h5"), false);
  ShapesParams params;
  params.input = path("meas.h5");
  params.quiet = true;
  EXPECT_EQ(params.output_files().front(), path("meas.equilateral.txt"));
  run_shapes(params, MPI_COMM_SELF);
  for (const std::string& file : params.output_files()) EXPECT_TRUE(fs::exists(file)) << file;
  EXPECT_TRUE(contains(lines_of(path("meas.isosceles.txt")).front(), "measurement of snap.hdf5"));
  // Again: refused, then allowed with --overwrite.
  EXPECT_EQ(error_of([&] { run_shapes(params, MPI_COMM_SELF); }).where(), path("meas.equilateral.txt"));
  params.overwrite = true;
  run_shapes(params, MPI_COMM_SELF);

  // A combined file, to another stem, with one generic pair of our own.
  write_combined_hdf5(on_real_binning(binning), path("comb.h5"), false);
  ShapesParams combined;
  combined.input = path("comb.h5");
  combined.output = path("tables/z0");
  combined.generic = {{0.1, 0.12}};
  combined.quiet = true;
  EXPECT_TRUE(contains(error_of([&] { run_shapes(combined, MPI_COMM_SELF); }).message(), "does not exist"));
  fs::create_directory(path("tables"));
  run_shapes(combined, MPI_COMM_SELF);
  EXPECT_EQ(combined.output_files().size(), 4u);
  for (const std::string& file : combined.output_files()) EXPECT_TRUE(fs::exists(file)) << file;
  EXPECT_TRUE(contains(lines_of(path("tables/z0.generic1.txt")).front(), "combine"));

  ShapesParams missing;
  EXPECT_EQ(error_of([&] { missing.validate(); }).where(), "--input");
  missing.input = path("nothing.h5");
  EXPECT_TRUE(contains(error_of([&] { missing.validate(); }).message(), "no such file"));
  const ShapesParams parsed = parse_shapes_args({"--input", "a.h5", "--generic", "0.1,0.2", "--output", "s"});
  EXPECT_EQ(parsed.input, "a.h5");
  EXPECT_EQ(parsed.output, "s");
  EXPECT_EQ(parsed.generic_pairs(), (std::vector<std::pair<double, double>>{{0.1, 0.2}}));
  EXPECT_EQ(error_of([] { parse_shapes_args({"--inptu", "a.h5"}); }).where(), "--inptu");
}

TEST_F(CombineFilesTest, MeasureShapesNamesItsTablesAndRefusesExistingOnes) {
  MeasureParams params;
  params.output = path("m.h5");
  EXPECT_TRUE(params.shape_files().empty());
  params.shapes = true;
  EXPECT_EQ(params.shape_files(), shape_set_paths(path("m.h5"), paper_generic_pairs()));
  EXPECT_EQ(parse_measure_args({"--shapes", "--fields-made-by", "Gadget-4 N-body"}).fields_made_by,
            std::optional<std::string>("Gadget-4 N-body"));
  EXPECT_TRUE(parse_measure_args({"--shapes"}).shapes);
}

TEST(CombineOptions, PositionalFilesAndRepeatedGeneric) {
  const CombineParams p =
      parse_combine_args({"a.h5", "--output", "out.h5", "b.h5", "--generic", "0.1,0.2", "--tables", "no",
                          "--generic=0.05, 0.06", "--overwrite", "c.h5"});
  EXPECT_EQ(p.inputs, (std::vector<std::string>{"a.h5", "b.h5", "c.h5"}));
  EXPECT_EQ(p.output, "out.h5");
  EXPECT_FALSE(p.tables);
  EXPECT_TRUE(p.overwrite);
  ASSERT_EQ(p.generic.size(), 2u);
  EXPECT_EQ(p.generic[1], (std::pair<double, double>{0.05, 0.06}));
  EXPECT_EQ(parse_combine_args({"--output", "o.h5", "--", "--odd-name.h5"}).inputs,
            (std::vector<std::string>{"--odd-name.h5"}));
  // Defaults: tables on, the paper's two generic pairs.
  const CombineParams d = parse_combine_args({"--output", "o.h5", "x.h5"});
  EXPECT_TRUE(d.tables);
  EXPECT_EQ(d.generic_pairs(), paper_generic_pairs());
  EXPECT_EQ(d.output_files(),
            (std::vector<std::string>{"o.h5", "o.equilateral.txt", "o.isosceles.txt", "o.squeezed.txt",
                                      "o.generic1.txt", "o.generic2.txt"}));

  EXPECT_EQ(error_of([] { parse_combine_args({"--outptu", "o.h5"}); }).where(), "--outptu");
  EXPECT_TRUE(contains(error_of([] { parse_combine_args({"--generic", "0.1"}); }).message(), "K1,K2"));
  EXPECT_EQ(error_of([] { parse_combine_args({"--tables=maybe"}); }).where(), "--tables");
  // A switch takes the next word only when it is a boolean: "maybe" is a member file.
  EXPECT_EQ(parse_combine_args({"--tables", "maybe"}).inputs, (std::vector<std::string>{"maybe"}));
  // Other subcommands still refuse positional arguments.
  EXPECT_EQ(error_of([] { parse_measure_args({"stray.h5"}); }).where(), "stray.h5");
}

TEST_F(CombineFilesTest, RunCombineWritesEverythingOrNothing) {
  const std::vector<std::string> inputs = write_members();
  CombineParams params;
  params.inputs = inputs;
  params.output = path("suite.h5");
  params.quiet = true;

  // An existing table is refused before anything is written.
  { std::ofstream(path("suite.squeezed.txt")) << "keep\n"; }
  const auto before = listing();
  Error e = error_of([&] { run_combine(params, MPI_COMM_SELF); });
  EXPECT_EQ(e.where(), path("suite.squeezed.txt"));
  EXPECT_EQ(listing(), before);
  fs::remove(path("suite.squeezed.txt"));

  // A bad member: nothing written.
  params.inputs.push_back(path("g10.h5"));
  e = error_of([&] { run_combine(params, MPI_COMM_SELF); });
  EXPECT_TRUE(contains(e.message(), "also in")) << e.message();
  EXPECT_FALSE(exists("suite.h5"));
  params.inputs.pop_back();

  // The output may not be a member.
  CombineParams clobber = params;
  clobber.output = inputs.front();
  clobber.overwrite = true;
  e = error_of([&] { run_combine(clobber, MPI_COMM_SELF); });
  EXPECT_TRUE(contains(e.message(), "is also an input")) << e.message();

  const CombinedMeasurement c = run_combine(params, MPI_COMM_SELF);
  for (const std::string& file : params.output_files()) EXPECT_TRUE(fs::exists(file)) << file;
  expect_same(read_combined_hdf5(path("suite.h5")), c);
  EXPECT_NEAR(c.bispectrum.ratio.err[0], 1.0 / 6, 1e-14);
  // Members were read from disk: the inputs are their paths, ordered by seed then G, +f, −f.
  EXPECT_EQ(c.inputs.front(), path("g10.h5"));
  EXPECT_EQ(c.inputs.back(), path("m30.h5"));
  // The rows {0,0,0} of the equilateral table carry the hand-computed ratio.
  bool found = false;
  for (const auto& line : lines_of(path("suite.equilateral.txt"))) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::vector<std::string> fields{std::istream_iterator<std::string>(in),
                                    std::istream_iterator<std::string>()};
    ASSERT_EQ(fields.size(), 23u);
    EXPECT_NEAR(std::stod(fields[17]), 11.0 / 6, 1e-9);  // ratio_mean
    EXPECT_NEAR(std::stod(fields[18]), 1.0 / 6, 1e-9);   // ratio_err
    found = true;
  }
  EXPECT_TRUE(found);

  // Existing outputs are kept without --overwrite and replaced with it.
  e = error_of([&] { run_combine(params, MPI_COMM_SELF); });
  EXPECT_EQ(e.where(), path("suite.h5"));
  params.overwrite = true;
  params.tables = false;
  params.inputs = {inputs[0], inputs[1]};  // one realization, no −f
  const CombinedMeasurement one = run_combine(params, MPI_COMM_SELF);
  EXPECT_EQ(read_combined_hdf5(path("suite.h5")).n_realizations, 1);
  EXPECT_TRUE(std::isnan(one.bispectrum.B_G.err[0]));
}

}  // namespace
}  // namespace bispec
