// The per-rank memory model printed before a run (pipeline/memory_estimate), against the README's
// formula worked out by hand.
#include <gtest/gtest.h>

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
  EXPECT_DOUBLE_EQ(cold.assignment, 2 * 24.0 * 8388608 + 8 * points);
  EXPECT_DOUBLE_EQ(cold.peak(), cold.bispectrum);  // the counts are no longer the peak
  const MemoryEstimate warm = estimate_memory(slab, 27, 8388608, false, true, Precision::Double, true);
  EXPECT_EQ(warm.triangle_counts, 0.0);
  EXPECT_DOUBLE_EQ(warm.bispectrum, (8.0 + 8.0 * 28) * points);
  EXPECT_DOUBLE_EQ(warm.assignment, 2 * 24.0 * 8388608 + 16 * points);
}
}  // namespace
}  // namespace bispec
