// Shells and triangle bins (docs/conventions.md: Shells and Triangles): the integer tie rule, the default and maximal kmax, and
// the triangle list, against values worked out by hand or by plain integer arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bispec/core/error.hpp"
#include "bispec/shells/binning.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Binning, DefaultsFollowThePaper) {
  // Δk = 3 k_f, kmin = Δk/2: centres at Δk, 2Δk, …; N = 256 gives 27 bispectrum shells below N/3.
  const Binning b = make_binning(256, 1000.0, 3.0, 0.0, 0.0, false);
  EXPECT_DOUBLE_EQ(b.kmin_f, 1.5);
  EXPECT_DOUBLE_EQ(b.center(0), 3.0);
  EXPECT_DOUBLE_EQ(b.center(4), 15.0);
  EXPECT_EQ(b.n_bispec, 27);  // hi(26) = 82.5 <= 85.33 < hi(27) = 85.5
  EXPECT_LE(b.hi(b.n_bispec - 1), 256 / 3.0);
  EXPECT_GT(b.hi(b.n_bispec), 256 / 3.0);
  // P(k) shells reach the one holding k_Ny = 128 k_f: lo(42) = 127.5.
  EXPECT_EQ(b.n_power, 43);
  EXPECT_NEAR(b.kf(), 2 * kPi / 1000.0, 1e-15);
  EXPECT_NEAR(b.kmax(), 82.5 * b.kf(), 1e-12);
}

TEST(Binning, TieOnAnEdgeGoesToTheUpperShell) {
  // dk = 2, kmin = k_f: edges at |n| = 1, 3, 5, …, so |n|^2 = 1, 9 and 25 sit exactly on edges.
  // kmin as a user types it, to 12 digits: kmin/k_f = 1.000000000000066 in floating point, which
  // would move |n| = 1 and 3 out of their shells unless edges are snapped to their intended values.
  const Binning b = make_binning(32, 1000.0, 2.0, 0.00628318530718, 0.0, false);
  EXPECT_DOUBLE_EQ(b.kmin_f, 1.0);
  EXPECT_EQ(b.bin_of(0), -1);  // k = 0 is never counted
  EXPECT_EQ(b.bin_of(1), 0);   // on the lower edge of shell 0
  EXPECT_EQ(b.bin_of(8), 0);
  EXPECT_EQ(b.bin_of(9), 1);   // |n| = 3: upper edge of shell 0, lower edge of shell 1
  EXPECT_EQ(b.bin_of(24), 1);
  EXPECT_EQ(b.bin_of(25), 2);
}

TEST(Binning, EveryModeAgreesWithIntegerEdgeArithmetic) {
  // Integer edges e_b = 1 + 2b: shell b iff e_b^2 <= n2 < e_{b+1}^2, compared in integers only.
  const Binning b = make_binning(64, 500.0, 2.0, 2 * kPi / 500.0, 0.0, false);
  for (std::int64_t n2 = 0; n2 <= 3 * 32 * 32; ++n2) {
    int expected = -1;
    for (int s = 0; s < b.n_power; ++s) {
      const std::int64_t lo = 1 + 2 * s, hi = 3 + 2 * s;
      if (lo * lo <= n2 && n2 < hi * hi) expected = s;
    }
    ASSERT_EQ(b.bin_of(n2), expected) << "n2 = " << n2;
  }
}

// docs/conventions.md: Shells: P shells run up to and including the one that holds k_Ny, also when an
// edge falls on k_Ny: every mode with |n| <= N/2 is in a written shell, whatever the binning.
TEST(Binning, ThePowerShellsHoldEveryModeUpToNyquist) {
  const double box = 100.0, kf = 2 * kPi / box;
  struct Case {
    double dk, kmin;  // kmin in h/Mpc (0: the default dk/2)
    int n_power;
  };
  // --dk 1 --kmin k_f: edges 1, 2, ..., 8 = N/2, so the last shell is [8, 9).
  for (const Case c : {Case{1, kf, 8}, Case{2, 2 * kf, 4}, Case{1, 0, 8}, Case{3, 0, 3}, Case{0.5, 0.5 * kf, 16}}) {
    const Binning b = make_binning(16, box, c.dk, c.kmin, 0.0, false);
    EXPECT_EQ(b.n_power, c.n_power) << "dk " << c.dk << ", kmin " << c.kmin / kf << " k_f";
    EXPECT_LE(b.lo(b.n_power - 1), 8.0 + 1e-12);
    EXPECT_GT(b.hi(b.n_power - 1), 8.0);
    for (int n2 = 1; n2 <= 64; ++n2) {
      if (n2 < b.kmin_f * b.kmin_f) continue;
      EXPECT_GE(b.bin_of(n2), 0) << "|n|^2 = " << n2 << " with dk " << c.dk << ", kmin " << c.kmin / kf << " k_f";
    }
  }
  // The modes at |n| = N/2 (|n|^2 = 64) go to the shell starting there.
  EXPECT_EQ(make_binning(16, box, 1, kf, 0.0, false).bin_of(64), 7);
}

TEST(Binning, KmaxAboveTheAliasFreeLimitNeedsPermission) {
  const double kf = 2 * kPi / 1000.0;
  EXPECT_THROW(make_binning(64, 1000.0, 3.0, 0.0, 25 * kf, false), Error);
  const Binning b = make_binning(64, 1000.0, 3.0, 0.0, 25 * kf, true);
  EXPECT_EQ(b.n_bispec, 7);  // hi = 4.5, 7.5, …, 22.5 <= 25
  // A smaller kmax keeps only the shells whose upper edge fits.
  EXPECT_EQ(make_binning(64, 1000.0, 3.0, 0.0, 10.6 * kf, false).n_bispec, 3);
  try {
    make_binning(64, 1000.0, 3.0, 0.0, 25 * kf, false);
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "--kmax");
  }
}

TEST(Binning, KOutsideTheMeshNamesTheNyquistFrequency) {
  // k_Ny = pi N / L = 64 pi / 1000 = 0.20106 h/Mpc: the message gives it and the value asked.
  const auto message_of = [](double kmin, double kmax) {
    try {
      make_binning(64, 1000.0, 3.0, kmin, kmax, true);
    } catch (const Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  const std::string kmax = message_of(0.0, 0.5);
  EXPECT_NE(kmax.find("--kmax: kmax = 0.5 h/Mpc is above the Nyquist frequency"), std::string::npos) << kmax;
  EXPECT_NE(kmax.find("k_Ny = pi N / L = 0.201062 h/Mpc (N = 64, L = 1000 Mpc/h)"), std::string::npos)
      << kmax;
  const std::string kmin = message_of(0.25, 0.0);
  EXPECT_NE(
      kmin.find("--kmin: kmin = 0.25 h/Mpc is at or above the Nyquist frequency k_Ny = pi N / L = 0.201062"),
      std::string::npos)
      << kmin;
  // Just below k_Ny is allowed with --allow-aliasing.
  EXPECT_EQ(message_of(0.0, 0.2), "no error");
}

TEST(Binning, RejectsImpossibleGrids) {
  EXPECT_THROW(make_binning(15, 1000.0, 3.0, 0.0, 0.0, false), Error);
  EXPECT_THROW(make_binning(2, 1000.0, 3.0, 0.0, 0.0, false), Error);
  EXPECT_THROW(make_binning(64, -1.0, 3.0, 0.0, 0.0, false), Error);
  EXPECT_THROW(make_binning(64, 1000.0, 0.0, 0.0, 0.0, false), Error);
  EXPECT_THROW(make_binning(8, 1000.0, 3.0, 0.0, 0.0, false), Error);  // first shell ends above N/3
}

TEST(Triangles, ClosedTriplesOfThreeShells) {
  // Centres 3, 6, 9: every sorted triple with c_l <= c_i + c_j.
  const Binning b = make_binning(32, 1000.0, 3.0, 0.0, 0.0, false);
  ASSERT_EQ(b.n_bispec, 3);
  const auto t = make_triangles(b, false);
  const std::vector<std::array<int, 3>> expected = {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 2}, {0, 2, 2},
                                                    {1, 1, 1}, {1, 1, 2}, {1, 2, 2}, {2, 2, 2}};
  ASSERT_EQ(t.size(), expected.size());
  for (std::size_t r = 0; r < t.size(); ++r) {
    EXPECT_EQ((std::array<int, 3>{t[r].i, t[r].j, t[r].l}), expected[r]);
    EXPECT_TRUE(t[r].closed);
  }
  // Open triples add (0,0,2): lo_2 = 7.5 < hi_0 + hi_0 = 9.
  const auto open = make_triangles(b, true);
  ASSERT_EQ(open.size(), expected.size() + 1);
  EXPECT_FALSE(open[2].closed);
  EXPECT_EQ((std::array<int, 3>{open[2].i, open[2].j, open[2].l}), (std::array<int, 3>{0, 0, 2}));
}

TEST(Triangles, SymmetryFactors) {
  EXPECT_EQ(symmetry_factor({2, 2, 2, true}), 6);
  EXPECT_EQ(symmetry_factor({1, 2, 2, true}), 2);
  EXPECT_EQ(symmetry_factor({1, 1, 2, true}), 2);
  EXPECT_EQ(symmetry_factor({0, 1, 2, true}), 1);
}

}  // namespace
}  // namespace bispec
