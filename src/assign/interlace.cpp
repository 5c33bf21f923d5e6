#include "bispec/assign/interlace.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void combine_interlaced(SlabField<double>& a, const SlabField<double>& b) {
  const SlabLayout& layout = a.layout();
  const SlabLayout& other = b.layout();
  if (layout.n != other.n || layout.local_n0 != other.local_n0 || layout.local_0_start != other.local_0_start)
    throw Error("interlacing", "the two deposits have different slab layouts");
  const std::ptrdiff_t n = layout.n;
  const std::ptrdiff_t nzc = layout.nz_complex();
  // The phase factorises over axes; the 1/2 of the average rides on the x factor.
  std::vector<std::complex<double>> phase(static_cast<std::size_t>(n));
  for (std::ptrdiff_t i = 0; i < n; ++i)
    phase[static_cast<std::size_t>(i)] =
        std::polar(1.0, kPi * static_cast<double>(signed_mode(i, n)) / static_cast<double>(n));

  std::complex<double>* out = a.modes();
  const std::complex<double>* shifted = b.modes();
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x) {
    const std::complex<double> px = 0.5 * phase[static_cast<std::size_t>(layout.local_0_start + x)];
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const std::complex<double> pxy = px * phase[static_cast<std::size_t>(y)];
      const std::size_t row = layout.complex_index(x, y, 0);
      for (std::ptrdiff_t k = 0; k < nzc; ++k)
        out[row + k] = 0.5 * out[row + k] + pxy * phase[static_cast<std::size_t>(k)] * shifted[row + k];
    }
  }
}

}  // namespace bispec
