#include "bispec/shells/shell_modes.hpp"

#include <cmath>

#include "bispec/fft/pruned_shell_fft.hpp"

namespace bispec {

ShellModes collect_shell_modes(const SlabLayout& layout, const Binning& binning) {
  ShellModes shells;
  shells.index.resize(static_cast<std::size_t>(binning.n_bispec));
  shells.knorm.resize(static_cast<std::size_t>(binning.n_bispec));
  for (int b = 0; b < binning.n_bispec; ++b) shells.band.push_back(shell_band(binning.hi(b), layout.n));
  const std::ptrdiff_t n = layout.n;
  // Bispectrum bins end below N/3, so only |n_d| < N/3 can contribute: skip the rest early.
  const double reach = binning.hi(binning.n_bispec - 1);
  for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl) {
    const std::int64_t nx = signed_mode(layout.local_0_start + xl, n);
    if (std::abs(static_cast<double>(nx)) >= reach) continue;
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const std::int64_t ny = signed_mode(y, n);
      if (std::abs(static_cast<double>(ny)) >= reach) continue;
      for (std::ptrdiff_t kz = 0; kz < layout.nz_complex(); ++kz) {
        if (static_cast<double>(kz) >= reach) break;
        const std::int64_t n2 = nx * nx + ny * ny + static_cast<std::int64_t>(kz) * kz;
        const int b = binning.bin_of(n2);
        if (b < 0 || b >= binning.n_bispec) continue;
        shells.index[static_cast<std::size_t>(b)].push_back(layout.complex_index(xl, y, kz));
        shells.knorm[static_cast<std::size_t>(b)].push_back(std::sqrt(static_cast<double>(n2)));
      }
    }
  }
  return shells;
}

}  // namespace bispec
