// The pruned shell inverse FFT against FFTW-MPI's full 3-D c2r transform: band-limited
// Hermitian modes of a random field, several bands in an interleaved order (plans are cached per
// band), both precisions, grids whose slabs are uneven or empty at 3 ranks. Compared as whole
// fields, each transform's rows placed where its layout (pencil_of_row) says.
#include <fftw3.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

// Modes of a random field with every component |n_x|, |n_y|, n_z < band kept, the rest zeroed.
template <class T>
SlabField<T> band_limited_modes(const SlabLayout& l, int band) {
  const int n = static_cast<int>(l.n);
  SlabField<T> f(l);
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        f.real()[(xl * n + y) * l.nz_padded() + z] =
            static_cast<T>(testing::quadratic_field_value(7, n, static_cast<int>(l.local_0_start + xl), y, z, 0.4));
  SlabFft<T> fft(f, MPI_COMM_WORLD, FFTW_ESTIMATE);
  fft.forward(f);
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl)
    for (int y = 0; y < n; ++y)
      for (int kz = 0; kz < l.nz_complex(); ++kz) {
        const bool inside = std::abs(signed_mode(l.local_0_start + xl, n)) < band &&
                            std::abs(signed_mode(y, n)) < band && kz < band;
        if (!inside) f.modes()[l.complex_index(xl, y, kz)] = 0;
      }
  return f;
}

// The largest |a - b| over the whole field (infinite where a point is missing, NaN), and in `scale`
// the largest |b|.
double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b, double& scale) {
  double diff = 0;
  scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(a[i] - b[i]);
    if (std::isnan(d)) return std::numeric_limits<double>::infinity();
    diff = std::max(diff, d);
    scale = std::max(scale, std::abs(b[i]));
  }
  return diff;
}

template <class T>
void check_against_fftw(int n, double tolerance) {
  const SlabLayout l = make_slab_layout(n, MPI_COMM_WORLD);
  SlabField<T> scratch(l);
  const SlabFft<T> full(scratch, MPI_COMM_WORLD, FFTW_ESTIMATE, FftDirections::InverseOnly);
  const std::vector<int> bands = {n / 3, 1, 2, n / 2 + 1, n / 3 + 1, 2, n / 2};
  const PrunedShellFft<T> pruned(l, MPI_COMM_WORLD, bands);
  // Planned for one band below n/2 only, odd, so that rounding it up (64^3) must widen the buffers.
  const int single = (n / 3) | 1;
  const PrunedShellFft<T> alone(l, MPI_COMM_WORLD, {single});
  for (const int band : bands) {
    SlabField<T> expected = band_limited_modes<T>(l, band);
    SlabField<T> got(l);
    std::memcpy(got.real(), expected.real(), expected.size() * sizeof(T));
    full.inverse(expected);
    pruned.inverse(got, band);
    const auto pencil_of = [&](const PrunedShellFft<T>& fft) {
      return [&fft](std::ptrdiff_t r) { return fft.pencil_of_row(r); };
    };
    const std::vector<double> reference =
        testing::gather_real_field(expected, testing::slab_pencil(l), MPI_COMM_WORLD);
    double scale = 0;
    const double diff = max_abs_difference(testing::gather_real_field(got, pencil_of(pruned), MPI_COMM_WORLD),
                                           reference, scale);
    if (band == n / 3) {  // the same modes (band n/3 <= single) through the other transform
      SlabField<T> again = band_limited_modes<T>(l, band);
      alone.inverse(again, single);
      double unused = 0;
      EXPECT_LE(max_abs_difference(testing::gather_real_field(again, pencil_of(alone), MPI_COMM_WORLD),
                                   reference, unused),
                tolerance * scale)
          << "n " << n << " single band";
    }
    EXPECT_GT(scale, 0.0) << "n " << n << " band " << band;
    EXPECT_LE(diff, tolerance * scale) << "n " << n << " band " << band << " ranks "
                                       << testing::size_of(MPI_COMM_WORLD);
  }
}

// 64^3 rounds bands up to even numbers (n/32): the odd ones exercise the rounding.
TEST(PrunedShellFft, MatchesTheFullTransformInDouble) {
  for (const int n : {16, 18, 4, 64}) check_against_fftw<double>(n, 1e-13);
}

TEST(PrunedShellFft, MatchesTheFullTransformInFloat) {
  for (const int n : {16, 18, 4, 64}) check_against_fftw<float>(n, 2e-6);
}

TEST(PrunedShellFft, BandOfAShell) {
  EXPECT_EQ(shell_band(4.5, 64), 5);   // |n| < 4.5: components up to 4
  EXPECT_EQ(shell_band(6.0, 64), 6);   // |n| < 6: components up to 5
  EXPECT_EQ(shell_band(40.0, 64), 33);  // clamped to n/2 + 1: no pruning
  EXPECT_EQ(shell_band(0.2, 64), 1);
}

}  // namespace
}  // namespace bispec
