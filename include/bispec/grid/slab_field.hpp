#pragma once
// A rank's slab of one mesh field in FFTW's in-place r2c layout, owning its FFTW-aligned memory.
// The same buffer is read as padded real values before a forward transform and as complex modes
// after it.
#include <complex>
#include <cstddef>
#include <memory>

#include "bispec/grid/slab_layout.hpp"

namespace bispec {

template <class T>
class SlabField {
 public:
  explicit SlabField(const SlabLayout& layout);
  SlabField(const SlabField&) = delete;
  SlabField& operator=(const SlabField&) = delete;
  SlabField(SlabField&&) noexcept = default;
  SlabField& operator=(SlabField&&) noexcept = default;

  const SlabLayout& layout() const { return layout_; }
  T* real() { return data_.get(); }
  const T* real() const { return data_.get(); }
  std::complex<T>* modes() { return reinterpret_cast<std::complex<T>*>(data_.get()); }
  const std::complex<T>* modes() const { return reinterpret_cast<const std::complex<T>*>(data_.get()); }
  std::size_t size() const { return layout_.real_alloc(); }
  void fill_zero();

 private:
  struct FftwFree {
    void operator()(T* p) const;
  };
  SlabLayout layout_;
  std::unique_ptr<T[], FftwFree> data_;
};

extern template class SlabField<float>;
extern template class SlabField<double>;

}  // namespace bispec
