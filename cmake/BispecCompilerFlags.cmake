# Compiler flags shared by every bispec target.
include(CheckCXXCompilerFlag)
if(BISPEC_NATIVE)
  check_cxx_compiler_flag(-march=native BISPEC_HAS_MARCH_NATIVE)
  if(BISPEC_HAS_MARCH_NATIVE)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
  endif()
endif()
# The triangle kernel uses `#pragma omp simd` reductions; -fopenmp-simd enables them without the
# OpenMP runtime.
check_cxx_compiler_flag(-fopenmp-simd BISPEC_HAS_OPENMP_SIMD)
if(BISPEC_HAS_OPENMP_SIMD)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fopenmp-simd>)
endif()

function(bispec_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
