#pragma once
// Which of this rank's stored Fourier modes fall in each bispectrum shell, so that shell fields can
// be filled by a scatter instead of a scan of the whole slab per shell.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bispec/grid/slab_layout.hpp"
#include "bispec/shells/binning.hpp"

namespace bispec {

struct ShellModes {
  // Per bispectrum bin: indices into the complex (half-spectrum) storage, and |n| of each mode.
  std::vector<std::vector<std::size_t>> index;
  std::vector<std::vector<double>> knorm;  // |n| in units of k_f
  // Per bin: every mode has |n_x|, |n_y|, n_z < band (for the pruned shell transform).
  std::vector<int> band;
};

ShellModes collect_shell_modes(const SlabLayout& layout, const Binning& binning);

// Full-grid multiplicity of a stored r2c mode (docs/conventions.md: Shells: a mode and its negative both count): the
// planes kz = 0 and (N even) kz = N/2 hold both members of each pair, every other plane stands for
// two modes.
inline int mode_multiplicity(std::ptrdiff_t kz, std::ptrdiff_t n) {
  return (kz == 0 || (n % 2 == 0 && kz == n / 2)) ? 1 : 2;
}

}  // namespace bispec
