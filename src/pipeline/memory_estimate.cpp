#include "bispec/pipeline/memory_estimate.hpp"

#include <algorithm>

namespace bispec {

double MemoryEstimate::peak() const { return std::max({assignment, triangle_counts, bispectrum}); }

MemoryEstimate estimate_memory(const SlabLayout& slab, int n_bispec_shells, std::size_t local_particles,
                               bool with_masses, bool interlace, Precision precision, bool counts_cached) {
  const double mesh_values = static_cast<double>(slab.real_alloc());
  const double field = 8.0 * mesh_values;  // one double mesh
  const double shell_value = precision == Precision::Single ? 4.0 : 8.0;
  const double particle_bytes = (with_masses ? 32.0 : 24.0) * static_cast<double>(local_particles);
  MemoryEstimate e;
  // As read plus the exchanged copy, while the mesh (and its interlaced twin) is filled.
  e.assignment = 2.0 * particle_bytes + field * (interlace ? 2.0 : 1.0);
  e.triangle_counts = counts_cached ? 0.0 : (3.0 * n_bispec_shells + 2.0) * field;
  e.bispectrum = field + shell_value * mesh_values * (n_bispec_shells + 1.0);
  return e;
}

}  // namespace bispec
