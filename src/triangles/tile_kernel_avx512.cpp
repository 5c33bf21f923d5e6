// The triangle-sum kernels compiled for AVX-512 (this file alone is built with -mavx512f when the
// build is portable, see src/CMakeLists.txt); triangle_sums.cpp calls them only on CPUs that have
// AVX-512F.
#include "tile_kernel.hpp"

#if !defined(__AVX512F__)
#error "tile_kernel_avx512.cpp must be compiled with -mavx512f"
#endif

namespace bispec::detail {

const KernelTable<float>& avx512_kernels(float) { return kernels<float>(); }
const KernelTable<double>& avx512_kernels(double) { return kernels<double>(); }

}  // namespace bispec::detail
