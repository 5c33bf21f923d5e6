#include "bispec/fft/slab_fft.hpp"

#include <fftw3-mpi.h>

#include <cmath>

#include "bispec/core/error.hpp"
#include "fftw_api.hpp"

namespace bispec {

namespace {
template <class T>
using Fftw = detail::FftwApi<T>;
}  // namespace

template <class T>
SlabFft<T>::SlabFft(SlabField<T>& example, MPI_Comm comm, unsigned fftw_flags, FftDirections directions)
    : layout_(example.layout()) {
  const bool both = directions == FftDirections::Both;
  if (both) forward_plan_ = FftwPlan<T>(Fftw<T>::mpi_r2c(layout_.n, example.real(), comm, fftw_flags));
  inverse_plan_ = FftwPlan<T>(Fftw<T>::mpi_c2r(layout_.n, example.real(), comm, fftw_flags));
  if ((both && !forward_plan_) || !inverse_plan_) throw Error("fft", "FFTW could not plan the transform");
}

template <class T>
void SlabFft<T>::forward(SlabField<T>& field) const {
  if (!forward_plan_) throw Error("fft", "this transform was planned for inverse transforms only");
  Fftw<T>::mpi_exec_r2c(forward_plan_.get(), field.real());
}

template <class T>
void SlabFft<T>::inverse(SlabField<T>& field) const {
  if (!inverse_plan_) throw Error("fft", "this transform was moved from");
  Fftw<T>::mpi_exec_c2r(inverse_plan_.get(), field.real());
}

template class SlabFft<float>;
template class SlabFft<double>;

void forward_transform_normalised(SlabField<double>& field, MPI_Comm comm) {
  // FFTW_ESTIMATE plans without touching the data already in the buffer.
  const SlabFft<double> fft(field, comm, FFTW_ESTIMATE);
  fft.forward(field);
  const SlabLayout& l = field.layout();
  const double scale = 1.0 / std::pow(static_cast<double>(l.n), 3);
  std::complex<double>* modes = field.modes();
  const std::size_t count = static_cast<std::size_t>(l.local_n0 * l.n * l.nz_complex());
  for (std::size_t m = 0; m < count; ++m) modes[m] *= scale;
}


FftwMpiSession::FftwMpiSession() {
  // Threads first, as FFTW's MPI interface requires; plans use one thread until set_threads().
  fftw_init_threads();
  fftwf_init_threads();
  fftw_mpi_init();
  fftwf_mpi_init();
}
FftwMpiSession::~FftwMpiSession() {
  fftw_mpi_cleanup();
  fftwf_mpi_cleanup();
}

}  // namespace bispec
