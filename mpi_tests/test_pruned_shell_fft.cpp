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

#include "bispec/core/error.hpp"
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

// spectrum() and to_real() chunk by chunk (chunk_rows rows, the last chunk shorter) against the
// full transform, with one field reused for every band as the shell cache does: it must be zero
// again after each spectrum(), and only the band's modes are written into it.
template <class T>
void check_chunks_against_fftw(int n, std::ptrdiff_t chunk_rows, double tolerance) {
  const SlabLayout l = make_slab_layout(n, MPI_COMM_WORLD);
  SlabField<T> scratch(l);
  const SlabFft<T> full(scratch, MPI_COMM_WORLD, FFTW_ESTIMATE, FftDirections::InverseOnly);
  const std::vector<int> bands = {n / 3, 1, n / 2 + 1, 2, n / 3 + 1};
  const PrunedShellFft<T> pruned(l, MPI_COMM_WORLD, bands, FftPlanning(), chunk_rows);
  ASSERT_EQ(pruned.chunk_rows(), std::min(chunk_rows, pruned.rows()));
  SlabField<T> field(l);
  typename PrunedShellFft<T>::Spectrum spectrum;
  for (const int band : bands) {
    SlabField<T> expected = band_limited_modes<T>(l, band);
    for (std::ptrdiff_t i = 0; i < l.local_n0 * n * l.nz_complex(); ++i)  // the slab's modes, not FFTW's spare room
      if (expected.modes()[i] != std::complex<T>(0)) field.modes()[i] = expected.modes()[i];
    full.inverse(expected);
    pruned.spectrum(field, band, spectrum);
    EXPECT_TRUE(std::all_of(field.real(), field.real() + field.size(), [](T v) { return v == T(0); }))
        << "n " << n << " band " << band << ": the field is not zero after spectrum()";
    // The chunks, one after the other, into one field in the transform's row layout.
    SlabField<T> got(l);
    const std::ptrdiff_t chunk = pruned.chunk_rows(), rows = pruned.rows();
    typename PrunedShellFft<T>::Buffer buffer;
    buffer.reserve(static_cast<std::size_t>(std::max<std::ptrdiff_t>(chunk, 1) * l.nz_complex()));
    for (std::ptrdiff_t first = 0; first < rows; first += chunk) {
      const std::ptrdiff_t count = std::min(chunk, rows - first);
      // Garbage where the padding goes: to_real() must zero it.
      std::fill_n(reinterpret_cast<T*>(buffer.data), count * l.nz_padded(), T(7));
      pruned.to_real(spectrum, first, count, reinterpret_cast<T*>(buffer.data));
      std::memcpy(got.real() + first * l.nz_padded(), buffer.data, sizeof(T) * count * l.nz_padded());
    }
    for (std::ptrdiff_t r = 0; r < rows; ++r)
      for (std::ptrdiff_t z = n; z < l.nz_padded(); ++z) EXPECT_EQ(got.real()[r * l.nz_padded() + z], T(0));
    double scale = 0;
    const double diff = max_abs_difference(
        testing::gather_real_field(got, [&](std::ptrdiff_t r) { return pruned.pencil_of_row(r); }, MPI_COMM_WORLD),
        testing::gather_real_field(expected, testing::slab_pencil(l), MPI_COMM_WORLD), scale);
    EXPECT_GT(scale, 0.0) << "n " << n << " band " << band;
    EXPECT_LE(diff, tolerance * scale) << "n " << n << " band " << band << " chunk " << chunk_rows;
  }
}

TEST(PrunedShellFft, ChunksOfTheLastPassMatchTheFullTransform) {
  for (const int n : {16, 18, 4}) check_chunks_against_fftw<double>(n, 7, 1e-13);
  check_chunks_against_fftw<double>(18, 1000, 1e-13);  // one chunk: the whole slab
  check_chunks_against_fftw<float>(64, 128, 2e-6);
}

TEST(PrunedShellFft, RefusesRowsThatAreNotOneOfItsChunks) {
  const SlabLayout l = make_slab_layout(16, MPI_COMM_WORLD);
  const PrunedShellFft<double> pruned(l, MPI_COMM_WORLD, {5}, FftPlanning(), 7);
  typename PrunedShellFft<double>::Spectrum spectrum;
  SlabField<double> field(l);
  pruned.spectrum(field, 5, spectrum);
  if (pruned.rows() < 8) return;
  std::vector<double> out(static_cast<std::size_t>(8 * l.nz_padded()));
  EXPECT_THROW(pruned.to_real(spectrum, 0, 8, out.data()), Error);
  EXPECT_THROW(pruned.to_real(spectrum, 1, 7, out.data()), Error) << "not a chunk boundary";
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
