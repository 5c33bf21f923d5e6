#include "bispec/fft/transposed_slab_fft.hpp"

#include <fftw3-mpi.h>

#include <algorithm>

#include "bispec/core/error.hpp"
#include "fftw_api.hpp"

namespace bispec {

namespace {
template <class T>
using Fftw = detail::FftwApi<T>;
}  // namespace

SlabLayout make_transposed_slab_layout(std::ptrdiff_t n, MPI_Comm comm) {
  SlabLayout layout = make_slab_layout(n, comm);
  // Both precisions share FFTW's block distribution; the transposed modes may need more room.
  ptrdiff_t n0 = 0, start0 = 0, n1 = 0, start1 = 0;
  const ptrdiff_t alloc_d =
      fftw_mpi_local_size_3d_transposed(n, n, n / 2 + 1, comm, &n0, &start0, &n1, &start1);
  const ptrdiff_t alloc_f =
      fftwf_mpi_local_size_3d_transposed(n, n, n / 2 + 1, comm, &n0, &start0, &n1, &start1);
  if (n0 != layout.local_n0 || start0 != layout.local_0_start)
    throw Error("fft", "FFTW's transposed layout does not share the slabs of the plain one");
  layout.alloc_complex = std::max({layout.alloc_complex, alloc_d, alloc_f});
  return layout;
}

template <class T>
TransposedSlabFft<T>::TransposedSlabFft(SlabField<T>& example, MPI_Comm comm, unsigned fftw_flags) {
  const SlabLayout& l = example.layout();
  modes_.n = l.n;
  ptrdiff_t n0 = 0, start0 = 0;
  const ptrdiff_t alloc = fftw_mpi_local_size_3d_transposed(l.n, l.n, l.n / 2 + 1, comm, &n0, &start0,
                                                            &modes_.local_n1, &modes_.local_1_start);
  if (alloc > l.alloc_complex || n0 != l.local_n0)
    throw Error("fft", "the field was not laid out for transposed modes (make_transposed_slab_layout)");
  forward_plan_ =
      FftwPlan<T>(Fftw<T>::mpi_r2c(l.n, example.real(), comm, fftw_flags | FFTW_MPI_TRANSPOSED_OUT));
  inverse_plan_ =
      FftwPlan<T>(Fftw<T>::mpi_c2r(l.n, example.real(), comm, fftw_flags | FFTW_MPI_TRANSPOSED_IN));
  if (!forward_plan_ || !inverse_plan_) throw Error("fft", "FFTW could not plan the transposed transforms");
}

template <class T>
void TransposedSlabFft<T>::forward(SlabField<T>& field) const {
  if (!forward_plan_) throw Error("fft", "this transform was moved from");
  Fftw<T>::mpi_exec_r2c(forward_plan_.get(), field.real());
}

template <class T>
void TransposedSlabFft<T>::inverse(SlabField<T>& field) const {
  if (!inverse_plan_) throw Error("fft", "this transform was moved from");
  Fftw<T>::mpi_exec_c2r(inverse_plan_.get(), field.real());
}

template class TransposedSlabFft<float>;
template class TransposedSlabFft<double>;

}  // namespace bispec
