#pragma once
// What a triangle bin is made of, independent of the field (docs/conventions.md: Estimators): the exact number of ordered
// fundamental triangles N_tri, the effective sides k1_eff, k2_eff, k3_eff (paper §3.2, k̃_i) and the
// effective angle cos12_eff (paper eq. thetaeff). All come from FFT products of unit shells and
// weighted unit shells, computed in double so that N_tri rounds to its exact integer.
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "bispec/core/log.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

struct TriangleGeometry {
  std::vector<std::int64_t> ntri;
  std::vector<double> k1_eff, k2_eff, k3_eff;  // in units of k_f
  std::vector<double> cos12_eff;
};

// Collective. Holds 3 double shell fields per bispectrum bin at its peak; with `group_size` > 0, 3 per
// bin of at most 3 groups of that many bins (triangles/shell_groups.hpp). The shell transforms are
// planned as `planning` says.
TriangleGeometry compute_triangle_geometry(const SlabLayout& layout, const Binning& binning,
                                           const ShellModes& shells, const std::vector<Triangle>& triangles,
                                           MPI_Comm comm, int group_size = 0,
                                           const FftPlanning& planning = FftPlanning());

}  // namespace bispec
