// The per-rank memory model printed before a run (pipeline/memory_estimate), against the README's
// formula worked out by hand.
#include <gtest/gtest.h>

#include <string>

#include "bispec/core/error.hpp"
#include "bispec/pipeline/memory_estimate.hpp"

// The memory model of the README against the numbers worked out by hand for 256^3 on 2 ranks.
namespace bispec {
namespace {
TEST(MemoryEstimate, MatchesTheReadmeModel) {
  SlabLayout slab;
  slab.n = 256;
  slab.local_n0 = 128;
  slab.alloc_complex = 128 * 256 * 129;
  const double points = 128.0 * 256 * 258;
  const MemoryEstimate cold = estimate_memory(slab, 27, 8388608, false, false, Precision::Single, false);
  // 3 double meshes, and 3 folded double fields per shell: 128 planes of 129 * 130 / 2 cells each.
  const double folded = 8.0 * 128 * 129 * 130 / 2;
  EXPECT_DOUBLE_EQ(folded_field_bytes(slab), folded);
  EXPECT_DOUBLE_EQ(cold.triangle_counts, 24.0 * points + 3 * 27 * folded);  // 0.89 GB
  EXPECT_DOUBLE_EQ(cold.bispectrum, (8.0 + 4.0 * 28) * points);
  // Two copies of the particles and an 8-byte slot index each while they are exchanged.
  EXPECT_DOUBLE_EQ(cold.assignment, (2 * 24.0 + 8) * 8388608 + 8 * points);
  EXPECT_DOUBLE_EQ(cold.peak(), cold.bispectrum);  // the counts are no longer the peak
  const MemoryEstimate warm = estimate_memory(slab, 27, 8388608, false, true, Precision::Double, true);
  EXPECT_EQ(warm.triangle_counts, 0.0);
  EXPECT_DOUBLE_EQ(warm.bispectrum, (8.0 + 8.0 * 28) * points);
  EXPECT_DOUBLE_EQ(warm.assignment, (2 * 24.0 + 8) * 8388608 + 16 * points);
}

// The power spectra alone (no bispectrum shells): the assignment stage is the peak, the shell stages
// hold nothing and no shell groups are planned, whatever the budget.
TEST(MemoryEstimate, PowerOnlyHasNoShellStages) {
  SlabLayout slab;
  slab.n = 256;
  slab.local_n0 = 128;
  slab.alloc_complex = 128 * 256 * 129;
  const MemoryEstimate full = estimate_memory(slab, 27, 8388608, false, false, Precision::Single, false);
  const MemoryEstimate power = estimate_memory(slab, 0, 8388608, false, false, Precision::Single, false);
  EXPECT_EQ(power.triangle_counts, 0.0);
  EXPECT_EQ(power.bispectrum, 0.0);
  EXPECT_DOUBLE_EQ(power.assignment, full.assignment);
  EXPECT_DOUBLE_EQ(power.peak(), power.assignment);
  const ShellGroupPlan groups = plan_shell_groups(slab, 0, Precision::Single, power, 1.01 * power.assignment);
  EXPECT_EQ(groups.counts, 0);
  EXPECT_EQ(groups.bispectrum, 0);
}

// Streamed particles: the chunk that fits the budget beside the meshes, two copies of each particle.
TEST(MemoryEstimate, ChunksFitTheBudgetBesideTheMeshes) {
  const double mesh = 1e9, per_particle = 12;  // float positions, no masses
  // 2 GB: 1 GB, less the process's own memory, of room for two copies of 12 bytes and an 8-byte index.
  EXPECT_EQ(choose_chunk_particles(0, 2e9, mesh, per_particle, 1u << 30),
            static_cast<std::uint64_t>((1e9 - process_baseline_bytes) / 32));
  // A share that fits is one chunk; no budget: the default chunk, or the share if smaller.
  EXPECT_EQ(choose_chunk_particles(0, 2e9, mesh, per_particle, 1000), 1000u);
  EXPECT_EQ(choose_chunk_particles(0, 0, mesh, per_particle, 1u << 30), default_chunk_particles);
  EXPECT_EQ(choose_chunk_particles(0, 0, mesh, per_particle, 5000), 5000u);
  // --chunk-particles wins over the budget, but never beyond the share.
  EXPECT_EQ(choose_chunk_particles(300, 2e9, mesh, per_particle, 1u << 30), 300u);
  EXPECT_EQ(choose_chunk_particles(300, 0, mesh, per_particle, 100), 100u);
  // A budget with no room beside the meshes is an error naming the option.
  try {
    choose_chunk_particles(0, 1.0001e9, mesh, per_particle, 1u << 30);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "--memory-budget") << e.message();
  }
  EXPECT_DOUBLE_EQ(particle_bytes(10, true, 4), 200.0);
  EXPECT_DOUBLE_EQ(particle_bytes(10, false, 8), 240.0);
  EXPECT_DOUBLE_EQ(exchange_bytes(10, false, 4), 320.0);
}

// On a shell grid (224^3 for kmax 0.3 h/Mpc in 1600 Mpc/h, 24 shells, 2 ranks) the shell stages hold
// fields of that grid, and each density's copy on it instead of the mesh; the assignment is the mesh's.
TEST(MemoryEstimate, ShellStagesOnTheShellGrid) {
  SlabLayout mesh;
  mesh.n = 512;
  mesh.local_n0 = 256;
  mesh.alloc_complex = 256 * 512 * 257;
  SlabLayout shell;
  shell.n = 224;
  shell.local_n0 = 112;
  shell.alloc_complex = 112 * 224 * 113;
  const double mesh_points = 256.0 * 512 * 514, shell_points = 112.0 * 224 * 226;
  const MemoryEstimate e = estimate_memory(mesh, 24, 1000, false, true, Precision::Single, false, 1, 8, &shell);
  // Two copies of 24 bytes per particle while they are exchanged, and the exchange's 8-byte slot index.
  EXPECT_DOUBLE_EQ(e.assignment, (2 * 24.0 + 8) * 1000 + 16 * mesh_points);
  EXPECT_DOUBLE_EQ(e.triangle_counts, 24.0 * shell_points + 3 * 24 * folded_field_bytes(shell));
  EXPECT_DOUBLE_EQ(e.bispectrum, (8.0 + 4.0 * 25) * shell_points);
  EXPECT_DOUBLE_EQ(folded_field_bytes(shell), 8.0 * 112 * 113 * 114 / 2);
}

// The number of GB in `message` after `marker`.
double gigabytes_after(const std::string& message, const std::string& marker) {
  const auto at = message.find(marker);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '" << marker << "' in: " << message;
    return 0;
  }
  return std::stod(message.substr(at + marker.size()));
}

// A refused --memory-budget names an amount that is enough: the need rounded up, never down
// (0.0712 GB needed is "at least 0.08 GB", not 0.07).
TEST(MemoryEstimate, TheAmountARefusalNamesIsEnough) {
  // The chunk of streamed particles: room for 65536 of them beside a 0.0351 GB mesh, 0.1012 GB in all.
  const double mesh = 0.0351e9, per_particle = 12;
  const double chunk_need = process_baseline_bytes + mesh + (2 * per_particle + 8) * min_budget_chunk_particles;
  try {
    choose_chunk_particles(0, 0.05e9, mesh, per_particle, 1u << 30);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const double asked = gigabytes_after(e.message(), "at least ");
    EXPECT_GE(asked * 1e9, chunk_need) << e.message();
    EXPECT_LT(asked * 1e9, chunk_need + 1e7) << e.message();
    EXPECT_NO_THROW(choose_chunk_particles(0, asked * 1e9, mesh, per_particle, 1u << 30));
  }

  // The assignment stage and the bispectrum's shells on a 64^3 mesh at 1 rank.
  SlabLayout slab;
  slab.n = 64;
  slab.local_n0 = 64;
  slab.alloc_complex = 64 * 64 * 33;
  MemoryEstimate e = estimate_memory(slab, 20, 0, false, false, Precision::Single, true);
  e.assignment = 0.0712e9;
  try {
    plan_shell_groups(slab, 20, Precision::Single, e, 0.05e9);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_GE(gigabytes_after(error.message(), "stage's ") * 1e9, e.assignment) << error.message();
  }
  e.assignment = 0;
  const double mesh_values = static_cast<double>(slab.real_alloc());
  const double shells_need = 8.0 * mesh_values + 4.0 * mesh_values + 3 * 4.0 * mesh_values;
  try {
    plan_shell_groups(slab, 20, Precision::Single, e, 0.5 * shells_need);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    const double asked = gigabytes_after(error.message(), "at least ");
    EXPECT_GE(asked * 1e9, shells_need) << error.message();
    EXPECT_NO_THROW(plan_shell_groups(slab, 20, Precision::Single, e, asked * 1e9));
  }
}
}  // namespace
}  // namespace bispec
