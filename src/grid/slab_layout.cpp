#include "bispec/grid/slab_layout.hpp"

#include <fftw3-mpi.h>

namespace bispec {

SlabLayout make_slab_layout(std::ptrdiff_t n, MPI_Comm comm) {
  SlabLayout layout;
  layout.n = n;
  layout.alloc_complex =
      fftw_mpi_local_size_3d(n, n, n / 2 + 1, comm, &layout.local_n0, &layout.local_0_start);
  // Single precision shares FFTW's block distribution; a buffer of this size serves both.
  ptrdiff_t local_n0_f = 0, start_f = 0;
  const ptrdiff_t alloc_f = fftwf_mpi_local_size_3d(n, n, n / 2 + 1, comm, &local_n0_f, &start_f);
  if (alloc_f > layout.alloc_complex) layout.alloc_complex = alloc_f;
  if (layout.alloc_complex < 1) layout.alloc_complex = 1;  // keep every allocation non-null
  return layout;
}

std::vector<int> plane_owners(const SlabLayout& layout, MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  long mine[2] = {static_cast<long>(layout.local_0_start), static_cast<long>(layout.local_n0)};
  std::vector<long> all(2 * static_cast<std::size_t>(size));
  MPI_Allgather(mine, 2, MPI_LONG, all.data(), 2, MPI_LONG, comm);
  std::vector<int> owners(static_cast<std::size_t>(layout.n), -1);
  for (int r = 0; r < size; ++r)
    for (long x = all[2 * r]; x < all[2 * r] + all[2 * r + 1]; ++x) owners[static_cast<std::size_t>(x)] = r;
  return owners;
}

}  // namespace bispec
