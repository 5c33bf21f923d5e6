#include "bispec/assign/window.hpp"

#include <cmath>
#include <vector>

#include "bispec/assign/mas_kernel.hpp"

namespace bispec {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

namespace {

// [sinc(π n / N)]^p for one axis.
double axis_window(std::ptrdiff_t n_mode, int ngrid, int order) {
  if (n_mode == 0) return 1;
  const double x = kPi * static_cast<double>(n_mode) / static_cast<double>(ngrid);
  return std::pow(std::sin(x) / x, order);
}

}  // namespace

double mas_window(std::ptrdiff_t nx, std::ptrdiff_t ny, std::ptrdiff_t nz, int ngrid, int order) {
  return axis_window(nx, ngrid, order) * axis_window(ny, ngrid, order) * axis_window(nz, ngrid, order);
}

void deconvolve_window(SlabField<double>& modes, MassAssignment mas) {
  const SlabLayout& layout = modes.layout();
  const std::ptrdiff_t n = layout.n;
  const std::ptrdiff_t nzc = layout.nz_complex();
  const int order = mas_order(mas);
  const int ngrid = static_cast<int>(n);
  // The window factorises over axes, so three short tables replace N^3 sin and pow calls.
  std::vector<double> inv_full(static_cast<std::size_t>(n)), inv_z(static_cast<std::size_t>(nzc));
  for (std::ptrdiff_t i = 0; i < n; ++i)
    inv_full[static_cast<std::size_t>(i)] = 1 / axis_window(signed_mode(i, n), ngrid, order);
  for (std::ptrdiff_t k = 0; k < nzc; ++k)
    inv_z[static_cast<std::size_t>(k)] = 1 / axis_window(k, ngrid, order);

  std::complex<double>* data = modes.modes();
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x) {
    const double ix = inv_full[static_cast<std::size_t>(layout.local_0_start + x)];
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const double ixy = ix * inv_full[static_cast<std::size_t>(y)];
      std::complex<double>* row = data + layout.complex_index(x, y, 0);
      for (std::ptrdiff_t k = 0; k < nzc; ++k) row[k] *= ixy * inv_z[static_cast<std::size_t>(k)];
    }
  }
}

}  // namespace bispec
