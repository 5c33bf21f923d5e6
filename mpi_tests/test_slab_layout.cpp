// Slabs of every rank tile the mesh exactly once, for grids that divide evenly, unevenly and that
// leave some ranks without planes.
#include <gtest/gtest.h>
#include <mpi.h>

#include <vector>

#include "bispec/grid/slab_layout.hpp"

namespace bispec {
namespace {

TEST(SlabLayout, SlabsTileTheGrid) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  for (std::ptrdiff_t n : {4, 6, 8, 32, 40, 64}) {
    const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
    long mine[2] = {static_cast<long>(layout.local_0_start), static_cast<long>(layout.local_n0)};
    std::vector<long> all(2 * static_cast<std::size_t>(size));
    MPI_Allgather(mine, 2, MPI_LONG, all.data(), 2, MPI_LONG, MPI_COMM_WORLD);
    std::vector<int> covered(static_cast<std::size_t>(n), 0);
    for (int r = 0; r < size; ++r) {
      EXPECT_GE(all[2 * r + 1], 0);
      for (long x = all[2 * r]; x < all[2 * r] + all[2 * r + 1]; ++x) {
        ASSERT_GE(x, 0);
        ASSERT_LT(x, n);
        ++covered[static_cast<std::size_t>(x)];
      }
    }
    for (std::ptrdiff_t x = 0; x < n; ++x) EXPECT_EQ(covered[static_cast<std::size_t>(x)], 1) << "n " << n << " plane " << x;
    // The owner table agrees with the slabs, and the allocation holds the padded slab.
    const std::vector<int> owners = plane_owners(layout, MPI_COMM_WORLD);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    for (std::ptrdiff_t x = 0; x < n; ++x) EXPECT_EQ(owners[static_cast<std::size_t>(x)] == rank, layout.owns_plane(x));
    EXPECT_GE(layout.real_alloc(), static_cast<std::size_t>(layout.local_n0 * n * layout.nz_padded()));
  }
}

}  // namespace
}  // namespace bispec
