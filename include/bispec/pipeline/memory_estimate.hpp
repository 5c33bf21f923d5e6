#pragma once
// Peak memory per rank, predicted before the large allocations (issue 6 / SPEC §12), from what the
// pipeline holds at once in each stage:
//   assignment:      particles (and their exchange copies) + the density mesh (+ interlaced copy);
//   triangle counts: 3 double unit-shell fields per bispectrum shell + the mesh + a plan buffer;
//   bispectrum:      1 shell field per shell in the chosen precision + the mesh + a plan buffer.
#include <cstddef>

#include "bispec/core/measure_params.hpp"
#include "bispec/grid/slab_layout.hpp"

namespace bispec {

struct MemoryEstimate {
  double assignment = 0, triangle_counts = 0, bispectrum = 0;  // bytes per rank
  double peak() const;
};

// `slab` is the largest slab of any rank; `local_particles` the most particles a rank holds (0 for a
// mesh); `counts_cached` drops the triangle-count stage.
MemoryEstimate estimate_memory(const SlabLayout& slab, int n_bispec_shells, std::size_t local_particles,
                               bool with_masses, bool interlace, Precision precision, bool counts_cached);

}  // namespace bispec
