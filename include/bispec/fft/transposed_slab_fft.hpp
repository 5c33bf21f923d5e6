#pragma once
// FFTW3-MPI in-place 3-D transforms that leave the modes transposed (FFTW_MPI_TRANSPOSED_OUT and
// _IN): a forward transform ends with the ky slabs [ky][kx][kz] on each rank instead of the kx slabs,
// and the inverse starts from them, which skips the global transpose back after the forward
// transform and the one before the inverse (half the time of the plain pair at 256^3 on 2 ranks,
// docs/evolve.md). For a computation that only multiplies the modes by a function of k between the
// two transforms (the PM force's potential), the layout of the modes does not matter.
#include <mpi.h>

#include <complex>
#include <cstddef>

#include "bispec/fft/fftw_plan.hpp"
#include "bispec/grid/slab_field.hpp"

namespace bispec {

// Which modes a rank holds between a forward and an inverse TransposedSlabFft: the ky planes
// [local_1_start, local_1_start + local_n1), each stored [kx][kz] with kz in [0, n/2].
struct TransposedModesLayout {
  std::ptrdiff_t n = 0;
  std::ptrdiff_t local_n1 = 0;       // ky planes held by this rank (may be 0)
  std::ptrdiff_t local_1_start = 0;  // first ky plane held
  std::ptrdiff_t nz_complex() const { return n / 2 + 1; }
  std::size_t complex_index(std::ptrdiff_t y_local, std::ptrdiff_t x, std::ptrdiff_t kz) const {
    return static_cast<std::size_t>((y_local * n + x) * nz_complex() + kz);
  }
};

// FFTW-MPI's slab layout of an n^3 r2c transform (as make_slab_layout) with room for the transposed
// modes too (collective).
SlabLayout make_transposed_slab_layout(std::ptrdiff_t n, MPI_Comm comm);

template <class T>
class TransposedSlabFft {
 public:
  // Plans on `example`'s buffer, laid out by make_transposed_slab_layout (its contents are destroyed
  // if flags measure). Collective.
  TransposedSlabFft(SlabField<T>& example, MPI_Comm comm, unsigned fftw_flags);
  TransposedSlabFft(const TransposedSlabFft&) = delete;
  TransposedSlabFft& operator=(const TransposedSlabFft&) = delete;
  TransposedSlabFft(TransposedSlabFft&&) noexcept = default;
  TransposedSlabFft& operator=(TransposedSlabFft&&) noexcept = default;

  const TransposedModesLayout& modes_layout() const { return modes_; }
  // Σ_x f(x) e^{-ik·x} (unnormalised), real slab → transposed modes, in place. Collective.
  void forward(SlabField<T>& field) const;
  // Σ_k f_k e^{+ik·x} over the full grid, transposed modes → real slab, in place. Collective.
  void inverse(SlabField<T>& field) const;

 private:
  FftwPlan<T> forward_plan_;
  FftwPlan<T> inverse_plan_;
  TransposedModesLayout modes_;
};

extern template class TransposedSlabFft<float>;
extern template class TransposedSlabFft<double>;

}  // namespace bispec
