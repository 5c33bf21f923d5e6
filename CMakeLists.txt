cmake_minimum_required(VERSION 3.18)
project(bispec VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(BISPEC_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(BISPEC_BUILD_TESTS "Build the test suites" ON)
option(BISPEC_BUILD_BENCH "Build the Google Benchmark kernels (needs libbenchmark-dev)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(MPI REQUIRED COMPONENTS CXX C)
find_package(FFTW3 REQUIRED)
find_package(HDF5Parallel REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 NO_MODULE)

include(BispecCompilerFlags)
include(BispecTesting)

file(GLOB_RECURSE BISPEC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM BISPEC_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.hpp.in
               ${CMAKE_BINARY_DIR}/generated/bispec/version.hpp @ONLY)

add_library(bispec_core STATIC ${BISPEC_CORE_SOURCES})
target_include_directories(bispec_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(bispec_core PUBLIC MPI::MPI_CXX FFTW3::fftw3_mpi FFTW3::fftw3f_mpi
                                         FFTW3::fftw3_omp FFTW3::fftw3f_omp HDF5Parallel::hdf5
                                         OpenMP::OpenMP_CXX)
if(TARGET Eigen3::Eigen)
  target_link_libraries(bispec_core PUBLIC Eigen3::Eigen)
endif()
bispec_set_warnings(bispec_core)

add_executable(bispec src/main.cpp)
target_link_libraries(bispec PRIVATE bispec_core)
bispec_set_warnings(bispec)

if(BISPEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(mpi_tests)
endif()
if(BISPEC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
