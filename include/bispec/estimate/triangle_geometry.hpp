#pragma once
// What a triangle bin is made of, independent of the field (docs/conventions.md: Estimators): the exact number of ordered
// fundamental triangles N_tri, the effective sides k1_eff, k2_eff, k3_eff (paper §3.1, k̃_i of eq. 31)
// and the effective angle cos12_eff (paper eq. 33). All come from FFT products of unit shells and
// weighted unit shells, computed in double so that N_tri rounds to its exact integer. Each leg may
// carry a mode weight w_a (shells/leg.hpp); the effective quantities are then means over the
// fundamental triangles weighted by w1(q1) w2(q2) w3(q3) (N_tri stays the unweighted count).
#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

#include "bispec/core/log.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/leg.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

struct TriangleGeometry {
  std::vector<std::int64_t> ntri;
  std::vector<double> k1_eff, k2_eff, k3_eff;  // in units of k_f
  std::vector<double> cos12_eff;
};

// Collective. Holds 3 double shell fields per bispectrum bin at its peak, folded to about 1/8 of the
// mesh (triangles/cell_folding.hpp) when every weight is isotropic; with `group_size` > 0, 3 per bin
// of at most 3 groups of that many bins (triangles/shell_groups.hpp). `weights` are those of the
// legs of bins i1, i2, i3. The shell transforms are planned as `planning` says.
TriangleGeometry compute_triangle_geometry(const SlabLayout& layout, const Binning& binning,
                                           const ShellModes& shells, const std::vector<Triangle>& triangles,
                                           MPI_Comm comm, int group_size = 0,
                                           const std::array<ModeWeight, 3>& weights = {},
                                           const FftPlanning& planning = FftPlanning());

}  // namespace bispec
