#include "bispec/grid/slab_field.hpp"

#include <fftw3.h>

#include <algorithm>
#include <new>

#include "bispec/core/memory_reuse.hpp"

namespace bispec {

namespace {
template <class T>
T* fftw_allocate(std::size_t count);
template <>
float* fftw_allocate<float>(std::size_t count) { return fftwf_alloc_real(count); }
template <>
double* fftw_allocate<double>(std::size_t count) { return fftw_alloc_real(count); }
}  // namespace

template <class T>
void SlabField<T>::FftwFree::operator()(T* p) const {
  if constexpr (std::is_same_v<T, float>) fftwf_free(p);
  else fftw_free(p);
}

template <class T>
SlabField<T>::SlabField(const SlabLayout& layout)
    : layout_(layout), data_(fftw_allocate<T>(layout.real_alloc())) {
  if (!data_) throw std::bad_alloc();
  populate_pages(data_.get(), sizeof(T) * layout.real_alloc());  // cheaper than faulting them in one by one
  fill_zero();
}

template <class T>
void SlabField<T>::fill_zero() {
  std::fill_n(data_.get(), layout_.real_alloc(), T(0));
}

template class SlabField<float>;
template class SlabField<double>;

}  // namespace bispec
