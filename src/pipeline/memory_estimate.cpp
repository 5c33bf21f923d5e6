#include "bispec/pipeline/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bispec/core/error.hpp"

namespace bispec {

double MemoryEstimate::peak() const { return std::max({assignment, triangle_counts, bispectrum}); }

double particle_bytes(std::size_t particles, bool with_masses, int position_bytes) {
  return (3.0 * position_bytes + (with_masses ? 8.0 : 0.0)) * static_cast<double>(particles);
}

double exchange_bytes(std::size_t particles, bool with_masses, int position_bytes) {
  // Two copies (as read, and packed for the exchange or received) and, when a rank keeps most of
  // its particles and packs them straight into the result, a send buffer of the at most third that
  // leave: 8 bytes a particle for three doubles (distribute/slab_exchange.cpp).
  return 2.0 * particle_bytes(particles, with_masses, position_bytes) + 8.0 * static_cast<double>(particles);
}

double assignment_mesh_bytes(const SlabLayout& slab, bool interlace, int n_fields) {
  const double field = 8.0 * static_cast<double>(slab.real_alloc());
  return field * (interlace ? 2.0 : 1.0) + (n_fields - 1.0) * field;
}

MemoryEstimate estimate_memory(const SlabLayout& slab, int n_bispec_shells, std::size_t local_particles,
                               bool with_masses, bool interlace, Precision precision, bool counts_cached,
                               int n_fields, int position_bytes, const SlabLayout* shell_slab) {
  const SlabLayout& shell = shell_slab ? *shell_slab : slab;
  const double mesh_values = static_cast<double>(shell.real_alloc());
  const double shell_field = 8.0 * mesh_values;  // one double field of the shell grid
  const double shell_value = precision == Precision::Single ? 4.0 : 8.0;
  MemoryEstimate e;
  // As read plus the exchanged copy, while the mesh (and its interlaced twin) is filled.
  e.assignment = exchange_bytes(local_particles, with_masses, position_bytes) +
                 assignment_mesh_bytes(slab, interlace, n_fields);
  if (n_bispec_shells == 0) return e;  // the power spectra alone: no shell stages
  e.triangle_counts =
      counts_cached ? 0.0 : (n_fields + 2.0) * shell_field + 3.0 * n_bispec_shells * folded_field_bytes(shell);
  e.bispectrum = n_fields * shell_field + shell_value * mesh_values * (n_fields * n_bispec_shells + 1.0);
  return e;
}

std::string gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GB", bytes / 1e9);
  return text;
}

namespace {

// An amount needed, rounded up to the 0.01 GB printed, so that the number given as --memory-budget
// is enough (a byte more than needed, so that the decimal number read back is not an ulp short).
std::string gigabytes_needed(double bytes) { return gigabytes(std::ceil((bytes + 1) / 1e7) * 1e7); }

// Group size for one stage; `peak` receives the stage's peak with it.
int group_size(double budget, double fixed, double per_bin, int n_bins, const char* stage, double& peak) {
  peak = fixed + per_bin * n_bins;
  if (budget <= 0 || peak <= budget || n_bins <= 3) return 0;
  const int g = static_cast<int>(std::floor((budget - fixed) / (3.0 * per_bin)));
  if (g < 1)
    throw Error("--memory-budget", gigabytes(budget) + " per rank is too small for the " + stage + ": at least " +
                                       gigabytes_needed(fixed + 3.0 * per_bin) + " (3 shells at once), or use more ranks");
  if (3 * g >= n_bins) return 0;
  peak = fixed + per_bin * 3.0 * g;
  return g;
}

}  // namespace

std::uint64_t choose_chunk_particles(std::uint64_t requested, double budget_bytes, double mesh_bytes,
                                     double bytes_per_particle, std::uint64_t largest_share) {
  const std::uint64_t most = std::max<std::uint64_t>(largest_share, 1);
  if (requested > 0) return std::min(requested, most);
  if (budget_bytes <= 0) return std::min(default_chunk_particles, most);
  const double in_flight = 2.0 * bytes_per_particle + 8.0;  // exchange_bytes of one particle
  const double room = (budget_bytes - process_baseline_bytes - mesh_bytes) / in_flight;
  if (!(room >= static_cast<double>(min_budget_chunk_particles)) && room < static_cast<double>(most))
    throw Error("--memory-budget",
                gigabytes(budget_bytes) + " per rank leaves no room for particles beside the assignment's meshes (" +
                    gigabytes(mesh_bytes) + "): at least " +
                    gigabytes_needed(process_baseline_bytes + mesh_bytes + in_flight * min_budget_chunk_particles) + ", or use more ranks");
  return room >= static_cast<double>(most) ? most : static_cast<std::uint64_t>(room);
}

ShellGroupPlan plan_shell_groups(const SlabLayout& slab, int n_bispec_shells, Precision precision,
                                 const MemoryEstimate& estimate, double budget_bytes, int n_fields) {
  const double mesh_values = static_cast<double>(slab.real_alloc());
  const double field = 8.0 * mesh_values;
  const double shell_value = precision == Precision::Single ? 4.0 : 8.0;
  if (budget_bytes > 0 && estimate.assignment > budget_bytes)
    throw Error("--memory-budget", gigabytes(budget_bytes) + " per rank is below the assignment stage's " +
                                       gigabytes_needed(estimate.assignment) + " (particles and mesh); use more ranks");
  ShellGroupPlan plan;
  // As estimate_memory: the counts hold 3 folded double fields per shell beside the mesh, the mesh
  // they are built in and the pruned FFT's buffers (one field each); the bispectrum 1 field per shell
  // beside the mesh and those buffers in the shells' precision.
  if (estimate.triangle_counts > 0)
    plan.counts = group_size(budget_bytes, (n_fields + 2.0) * field, 3.0 * folded_field_bytes(slab), n_bispec_shells,
                             "triangle counts", plan.counts_bytes);
  plan.bispectrum = group_size(budget_bytes, n_fields * field + shell_value * mesh_values, n_fields * shell_value * mesh_values,
                               n_bispec_shells, "bispectrum", plan.bispectrum_bytes);
  return plan;
}

}  // namespace bispec
