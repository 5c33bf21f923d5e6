#pragma once
// Peak memory per rank, predicted before the large allocations (docs/conventions.md: Performance options), from what the
// pipeline holds at once in each stage:
//   assignment:      particles (and their exchange copies) + the density mesh (+ interlaced copy);
//   triangle counts: the folded cells (1/8 of the mesh, triangles/cell_folding.hpp) of 3 double
//                    unit-shell fields per bispectrum shell + the mesh + the double mesh each field
//                    is built in + one field for the pruned shell FFT (its scratch while planning,
//                    then its two middle-pass buffers of at most 2/3 of a field each at kmax = N/3
//                    with several ranks);
//   bispectrum:      1 shell field per shell in the chosen precision + the mesh + that one field,
//                    and as many fields per shell and meshes as there are density fields (several
//                    inputs: cross-spectra).
// On a smaller shell grid (shells/shell_grid.hpp) the two shell stages' fields are of that grid, and
// "the mesh" they hold is each density's copy on it (the full meshes are freed before them).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bispec/shells/shell_choices.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/triangles/cell_folding.hpp"  // folded_field_bytes

namespace bispec {

struct MemoryEstimate {
  double assignment = 0, triangle_counts = 0, bispectrum = 0;  // bytes per rank
  double peak() const;
};

// `slab` is the largest slab of any rank; `local_particles` the most particles a rank holds at once
// (0 for a mesh; one chunk when the particles are streamed), with positions of `position_bytes`
// each (8, or 4 for a float snapshot streamed); `counts_cached` drops the triangle-count stage;
// `shell_slab`, if given, is the largest slab of the shell grid. No bispectrum shells (the power
// spectra alone, --no-bispectrum) leave the assignment stage only.
MemoryEstimate estimate_memory(const SlabLayout& slab, int n_bispec_shells, std::size_t local_particles,
                               bool with_masses, bool interlace, Precision precision, bool counts_cached,
                               int n_fields = 1, int position_bytes = 8, const SlabLayout* shell_slab = nullptr);

// Bytes of one copy of `particles` (positions, and masses if any).
double particle_bytes(std::size_t particles, bool with_masses, int position_bytes = 8);
// What `particles` take while they are exchanged: two copies and 8 bytes each for the send buffer.
double exchange_bytes(std::size_t particles, bool with_masses, int position_bytes = 8);
// `bytes` as the logs print it, "1.23 GB".
std::string gigabytes(double bytes);

// The meshes the assignment stage holds beside its particles: the mesh being filled (and its
// interlaced twin) and the density fields of the inputs already done.
double assignment_mesh_bytes(const SlabLayout& slab, bool interlace, int n_fields = 1);

// docs/conventions.md: Performance options (streamed particles): the particles per rank of each
// chunk, at most `largest_share` (the most any rank reads). `requested` > 0 (--chunk-particles) is
// taken as it is; else, with a budget, the largest chunk whose exchange_bytes (`bytes_per_particle`
// = particle_bytes of one) fit in the budget beside `mesh_bytes` and the process's own memory
// (process_baseline_bytes: the program and its MPI, HDF5 and FFTW libraries, about 40 MB resident
// on the development machine), an Error
// naming --memory-budget if fewer than min_budget_chunk_particles fit; else default_chunk_particles.
constexpr std::uint64_t default_chunk_particles = std::uint64_t(1) << 24;
constexpr std::uint64_t min_budget_chunk_particles = std::uint64_t(1) << 16;
constexpr double process_baseline_bytes = 64e6;
std::uint64_t choose_chunk_particles(std::uint64_t requested, double budget_bytes, double mesh_bytes,
                                     double bytes_per_particle, std::uint64_t largest_share);

// docs/conventions.md: Performance options --memory-budget: the shell group sizes (triangles/shell_groups.hpp) that keep each shell
// stage under `budget_bytes` per rank; 0 means all shells at once (they fit, or no budget). A stage
// holding fixed + n × per_bin bytes keeps 3 groups of g bins when all n do not fit, g as large as fits.
// A budget below one pass of 3 single-shell groups (or below the assignment stage) is an Error naming
// --memory-budget with the smallest budget that works.
struct ShellGroupPlan {
  int counts = 0, bispectrum = 0;
  double counts_bytes = 0, bispectrum_bytes = 0;  // the stages' peaks with these groups
};
// `slab` is the shell grid's largest slab.
ShellGroupPlan plan_shell_groups(const SlabLayout& slab, int n_bispec_shells, Precision precision,
                                 const MemoryEstimate& estimate, double budget_bytes, int n_fields = 1);

}  // namespace bispec
