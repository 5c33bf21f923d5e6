#pragma once
// Which x-planes of the N^3 mesh a rank owns, as FFTW-MPI distributes them (slabs along the first
// axis), and the index arithmetic of its in-place r2c storage.
#include <mpi.h>

#include <cstddef>
#include <vector>

namespace bispec {

struct SlabLayout {
  std::ptrdiff_t n = 0;              // mesh points per side
  std::ptrdiff_t local_n0 = 0;       // x-planes owned by this rank (may be 0)
  std::ptrdiff_t local_0_start = 0;  // first owned x-plane
  std::ptrdiff_t alloc_complex = 0;  // complex elements FFTW asks us to allocate

  std::ptrdiff_t nz_complex() const { return n / 2 + 1; }
  std::ptrdiff_t nz_padded() const { return 2 * (n / 2 + 1); }
  // Real (padded) storage: [local x][y][z padded].
  std::size_t real_index(std::ptrdiff_t x_local, std::ptrdiff_t y, std::ptrdiff_t z) const {
    return static_cast<std::size_t>((x_local * n + y) * nz_padded() + z);
  }
  // Complex storage: [local x][y][kz], kz in [0, n/2].
  std::size_t complex_index(std::ptrdiff_t x_local, std::ptrdiff_t y, std::ptrdiff_t kz) const {
    return static_cast<std::size_t>((x_local * n + y) * nz_complex() + kz);
  }
  std::size_t real_alloc() const { return static_cast<std::size_t>(2 * alloc_complex); }
  bool owns_plane(std::ptrdiff_t x_global) const {
    return x_global >= local_0_start && x_global < local_0_start + local_n0;
  }
};

// FFTW-MPI's slab layout of an n^3 real-to-complex transform on `comm` (collective).
SlabLayout make_slab_layout(std::ptrdiff_t n, MPI_Comm comm);

// For every global x-plane, the rank of `comm` that owns it (collective).
std::vector<int> plane_owners(const SlabLayout& layout, MPI_Comm comm);

// Signed integer mode index of storage index i along a full axis: [0, n/2) -> i, [n/2, n) -> i - n
// for even n (the Nyquist index is -n/2); [0, (n-1)/2] -> i, the rest -> i - n for odd n (a shell
// grid, docs/conventions.md: Shells).
inline std::ptrdiff_t signed_mode(std::ptrdiff_t i, std::ptrdiff_t n) { return i < (n + 1) / 2 ? i : i - n; }

}  // namespace bispec
