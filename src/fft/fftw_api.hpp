#pragma once
// FFTW's C interface for one precision, FftwApi<double> (fftw_*) or FftwApi<float> (fftwf_*), as
// the shell transforms, the slab transforms and the wisdom files use it. Both are generated from
// one definition, since the two interfaces differ only in their prefix.
#include <fftw3-mpi.h>
#include <mpi.h>

#include <complex>
#include <cstddef>

namespace bispec::detail {

template <class T>
struct FftwApi;

#define BISPEC_FFTW_API(T, P, NAME, MPI_TYPE)                                                              \
  template <>                                                                                           \
  struct FftwApi<T> {                                                                                   \
    using plan = P##plan;                                                                               \
    using complex = P##complex;                                                                         \
    using iodim = P##iodim64;                                                                           \
    static constexpr const char* name = NAME;                                                           \
    static MPI_Datatype mpi() { return MPI_TYPE; }                                                      \
    static complex* c(std::complex<T>* z) { return reinterpret_cast<complex*>(z); }                     \
    /* FFTW-MPI 3-D transforms, in place on a padded slab. */                                           \
    static plan mpi_r2c(std::ptrdiff_t n, T* data, MPI_Comm comm, unsigned flags) {                     \
      return P##mpi_plan_dft_r2c_3d(n, n, n, data, reinterpret_cast<complex*>(data), comm, flags);      \
    }                                                                                                   \
    static plan mpi_c2r(std::ptrdiff_t n, T* data, MPI_Comm comm, unsigned flags) {                     \
      return P##mpi_plan_dft_c2r_3d(n, n, n, reinterpret_cast<complex*>(data), data, comm, flags);      \
    }                                                                                                   \
    static void mpi_exec_r2c(plan p, T* data) {                                                         \
      P##mpi_execute_dft_r2c(p, data, reinterpret_cast<complex*>(data));                                \
    }                                                                                                   \
    static void mpi_exec_c2r(plan p, T* data) {                                                         \
      P##mpi_execute_dft_c2r(p, reinterpret_cast<complex*>(data), data);                                \
    }                                                                                                   \
    /* Local 1-D transforms, in place: backward c2c (guru) and c2r rows of a padded layout. */          \
    static plan guru_backward(int rank, const iodim* dims, int howmany_rank, const iodim* howmany,        \
                              std::complex<T>* data, unsigned flags) {                                  \
      return P##plan_guru64_dft(rank, dims, howmany_rank, howmany, c(data), c(data), FFTW_BACKWARD, flags); \
    }                                                                                                   \
    static plan rows_c2r(int n, int howmany, std::complex<T>* data, unsigned flags) {                   \
      const int nzc = n / 2 + 1;                                                                        \
      return P##plan_many_dft_c2r(1, &n, howmany, c(data), nullptr, 1, nzc, reinterpret_cast<T*>(data), \
                                  nullptr, 1, 2 * nzc, flags);                                          \
    }                                                                                                   \
    static void exec(plan p, std::complex<T>* data) { P##execute_dft(p, c(data), c(data)); }            \
    static void exec_c2r(plan p, std::complex<T>* data) {                                               \
      P##execute_dft_c2r(p, c(data), reinterpret_cast<T*>(data));                                       \
    }                                                                                                   \
    static void destroy(plan p) { P##destroy_plan(p); }                                                 \
    /* Memory with FFTW's alignment. */                                                                 \
    static std::complex<T>* alloc_complex(std::size_t count) {                                          \
      return reinterpret_cast<std::complex<T>*>(P##alloc_complex(count));                               \
    }                                                                                                   \
    static void free(void* p) { P##free(p); }                                                           \
    /* Wisdom. */                                                                                       \
    static int import_file(const char* f) { return P##import_wisdom_from_filename(f); }                 \
    static int export_file(const char* f) { return P##export_wisdom_to_filename(f); }                   \
    static char* wisdom_string() { return P##export_wisdom_to_string(); }                               \
    static void forget() { P##forget_wisdom(); }                                                        \
    static void broadcast(MPI_Comm comm) { P##mpi_broadcast_wisdom(comm); }                             \
    static void gather(MPI_Comm comm) { P##mpi_gather_wisdom(comm); }                                   \
    static void plan_with_threads(int threads) { P##plan_with_nthreads(threads); }                      \
  };

BISPEC_FFTW_API(double, fftw_, "double", MPI_DOUBLE)
BISPEC_FFTW_API(float, fftwf_, "float", MPI_FLOAT)
#undef BISPEC_FFTW_API

}  // namespace bispec::detail
