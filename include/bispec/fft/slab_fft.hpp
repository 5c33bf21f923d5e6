#pragma once
// FFTW3-MPI plans for in-place transforms of SlabField<T>, owned by RAII types. A plan is made once
// (collectively) against one field and executed on any field with the same layout.
//
// Conventions (docs/conventions.md: Units and Fourier convention): forward() computes Σ_x f(x) e^{-ik·x} (unnormalised; callers scale by
// 1/N^3 to get δ_k), inverse() computes Σ_k f_k e^{+ik·x} over the full grid.
#include <mpi.h>

#include <memory>

#include "bispec/fft/fftw_plan.hpp"
#include "bispec/grid/slab_field.hpp"

namespace bispec {

// Which transforms a SlabFft plans: shell fields only need the inverse, and with FFTW_MEASURE a plan
// costs seconds at 256^3.
enum class FftDirections { Both, InverseOnly };

template <class T>
class SlabFft {
 public:
  // Plans on `example`'s buffer (its contents are destroyed if flags measure).
  SlabFft(SlabField<T>& example, MPI_Comm comm, unsigned fftw_flags,
          FftDirections directions = FftDirections::Both);
  SlabFft(const SlabFft&) = delete;
  SlabFft& operator=(const SlabFft&) = delete;
  SlabFft(SlabFft&&) noexcept = default;
  SlabFft& operator=(SlabFft&&) noexcept = default;

  void forward(SlabField<T>& field) const;  // real -> modes, in place (throws if not planned)
  void inverse(SlabField<T>& field) const;  // modes -> real, in place

 private:
  FftwPlan<T> forward_plan_;  // empty with FftDirections::InverseOnly
  FftwPlan<T> inverse_plan_;
  SlabLayout layout_;
};

extern template class SlabFft<float>;
extern template class SlabFft<double>;

// In place: real δ(x) -> δ_k = (1/N^3) Σ_x δ(x) e^{-ik·x} (docs/conventions.md: Units and Fourier convention). Collective.
void forward_transform_normalised(SlabField<double>& field, MPI_Comm comm);

// FFTW-MPI library set-up; one instance lives for the program (or test binary), after MPI_Init.
class FftwMpiSession {
 public:
  FftwMpiSession();
  ~FftwMpiSession();
  FftwMpiSession(const FftwMpiSession&) = delete;
  FftwMpiSession& operator=(const FftwMpiSession&) = delete;
};

}  // namespace bispec
