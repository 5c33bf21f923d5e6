cmake_minimum_required(VERSION 3.18)
project(bispec VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Off by default: a build on a login node must run on every compute node (docs/building.md).
option(BISPEC_NATIVE "Optimise for the build machine's CPU (-march=native); the binaries may then not run on older CPUs" OFF)
option(BISPEC_BUILD_TESTS "Build the test suites" ON)
option(BISPEC_BUILD_BENCH "Build the Google Benchmark kernels (needs libbenchmark-dev)" OFF)
option(BISPEC_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ON)
option(BISPEC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(MPI REQUIRED COMPONENTS CXX C)
find_package(FFTW3 REQUIRED)
find_package(HDF5Parallel REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(BispecCompilerFlags)
include(BispecSourceCheck)
include(BispecTesting)

if(BISPEC_BUILD_TESTS)
  enable_testing()  # before python/, which registers its tests too
endif()
add_subdirectory(src)
if(BISPEC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BISPEC_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(mpi_tests)
endif()
if(BISPEC_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(BispecInstall)
