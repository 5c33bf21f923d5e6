// The choice of the shell grid (docs/conventions.md: Shells): the smallest FFT-friendly M (prime
// factors 2, 3, 5, 7 only) with M > 3 kmax/k_f, or the mesh when no such M is below it. Checked
// against the 7-smooth numbers generated as products 2^a 3^b 5^c 7^d, not by factoring.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "bispec/shells/shell_grid.hpp"

namespace bispec {
namespace {

std::vector<long> smooth_numbers_up_to(long limit) {
  std::set<long> found;
  for (long a = 1; a <= limit; a *= 2)
    for (long b = a; b <= limit; b *= 3)
      for (long c = b; c <= limit; c *= 5)
        for (long d = c; d <= limit; d *= 7) found.insert(d);
  return {found.begin(), found.end()};
}

TEST(ShellGridChoice, FftFriendlyAreTheSevenSmoothNumbers) {
  const std::vector<long> smooth = smooth_numbers_up_to(5000);
  for (long n = 1; n <= 5000; ++n)
    EXPECT_EQ(fft_friendly(n), std::binary_search(smooth.begin(), smooth.end(), n)) << n;
  EXPECT_FALSE(fft_friendly(0));
  EXPECT_FALSE(fft_friendly(-4));
}

TEST(ShellGridChoice, SmallestFriendlyGridAboveThreeKmax) {
  const std::vector<long> smooth = smooth_numbers_up_to(5000);
  for (int i = 1; i < 4000; ++i) {
    const double kmax_f = 0.37 * i + 0.001;  // kmax in units of k_f; 3 kmax/k_f never near an integer
    const long expected =
        *std::upper_bound(smooth.begin(), smooth.end(), static_cast<long>(std::floor(3 * kmax_f)));
    const int ngrid = 4096;
    const int m = shell_grid_size(ngrid, kmax_f);
    EXPECT_EQ(m, std::min<long>(expected, ngrid)) << kmax_f;
    if (m < ngrid) {
      EXPECT_GT(m, 3 * kmax_f) << kmax_f;
    }
  }
  // Worked cases: 26 = 2 x 13 is skipped for 27; an edge with 3 kmax/k_f an integer needs the next
  // size (5 k_f: 15 is not above 15).
  EXPECT_EQ(shell_grid_size(32, 8.5), 27);
  EXPECT_EQ(shell_grid_size(32, 6.5), 20);
  EXPECT_EQ(shell_grid_size(64, 5.0), 16);
  // The mesh itself when no smaller grid is exact: kmax = N k_f/3, or above it (--allow-aliasing).
  EXPECT_EQ(shell_grid_size(32, 32.0 / 3), 32);
  EXPECT_EQ(shell_grid_size(32, 10.4), 32);  // 31.2 -> 32 = the mesh
  EXPECT_EQ(shell_grid_size(32, 14.0), 32);
}

TEST(ShellGridChoice, FromTheBinning) {
  // The paper's cut: kmax 0.3 h/Mpc in 1600 Mpc/h, Δk = 3 k_f from 1.5 k_f: the last edge is 73.5 k_f,
  // 3 x 73.5 = 220.5, and 221 = 13 x 17, 222 = 2 x 3 x 37, 224 = 2^5 x 7.
  const Binning b256 = make_binning(256, 1600, 3, 0, 0.3, false);
  EXPECT_DOUBLE_EQ(b256.hi(b256.n_bispec - 1), 73.5);
  EXPECT_EQ(shell_grid_size(b256, ShellGridChoice::Auto, 0.3), 224);
  EXPECT_EQ(shell_grid_size(b256, ShellGridChoice::Full, 0.3), 256);
  const Binning b512 = make_binning(512, 1600, 3, 0, 0.3, false);
  EXPECT_EQ(shell_grid_size(b512, ShellGridChoice::Auto, 0.3), 224);
  // The default kmax (N k_f/3) keeps the mesh, although its last edge (82.5 k_f at 256^3: M would be
  // 250) lies below N k_f/3; so does a --kmax of N k_f/3 itself.
  const Binning whole = make_binning(256, 1600, 3, 0, 0, false);
  EXPECT_EQ(shell_grid_size(whole, ShellGridChoice::Auto, 0), 256);
  EXPECT_EQ(shell_grid_size(whole, ShellGridChoice::Auto, 256 / 3.0 * whole.kf()), 256);
  EXPECT_EQ(shell_grid_size(whole, ShellGridChoice::Auto, 0.999 * 256 / 3.0 * whole.kf()), 250);
  // The shell grid's binning: the same shells, keyed by M.
  const Binning on = on_shell_grid(b512, 224);
  EXPECT_EQ(on.ngrid, 224);
  EXPECT_EQ(on.n_bispec, b512.n_bispec);
  EXPECT_EQ(on.kmax(), b512.kmax());
}

// An odd grid has no Nyquist index: its modes are -(n-1)/2 .. (n-1)/2; an even one keeps -n/2.
TEST(ShellGridChoice, SignedModesOfOddAndEvenAxes) {
  const std::vector<std::ptrdiff_t> odd = {0, 1, 2, -2, -1}, even = {0, 1, 2, -3, -2, -1};
  for (std::ptrdiff_t i = 0; i < 5; ++i) EXPECT_EQ(signed_mode(i, 5), odd[static_cast<std::size_t>(i)]) << i;
  for (std::ptrdiff_t i = 0; i < 6; ++i) EXPECT_EQ(signed_mode(i, 6), even[static_cast<std::size_t>(i)]) << i;
}

}  // namespace
}  // namespace bispec
