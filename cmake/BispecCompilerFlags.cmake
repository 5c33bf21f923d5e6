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

# AddressSanitizer + UndefinedBehaviorSanitizer for every target (scripts/sanitize.sh, in CI).
# -O1 keeps the tests fast enough while the reports still point at the right lines; undefined
# behaviour aborts instead of printing and going on, so that it fails the test.
if(BISPEC_SANITIZE)
  add_compile_options(-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

function(bispec_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
