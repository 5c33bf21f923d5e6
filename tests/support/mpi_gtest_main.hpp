#pragma once
// A GoogleTest main for binaries that use MPI: initialises MPI and FFTW-MPI, lets only rank 0
// print, and makes every rank's failure count (mpiexec returns non-zero if any rank fails).
#include <gtest/gtest.h>
#include <mpi.h>

#include "bispec/fft/slab_fft.hpp"

#define BISPEC_MPI_GTEST_MAIN                                                        \
  int main(int argc, char** argv) {                                                  \
    MPI_Init(&argc, &argv);                                                          \
    int bispec_rank = 0;                                                             \
    MPI_Comm_rank(MPI_COMM_WORLD, &bispec_rank);                                     \
    ::testing::InitGoogleTest(&argc, argv);                                          \
    if (bispec_rank != 0) {                                                          \
      auto& listeners = ::testing::UnitTest::GetInstance()->listeners();             \
      delete listeners.Release(listeners.default_result_printer());                  \
    }                                                                                \
    int bispec_result = 0;                                                           \
    {                                                                                \
      bispec::FftwMpiSession fftw_session;                                           \
      bispec_result = RUN_ALL_TESTS();                                               \
    }                                                                                \
    int bispec_any = 0;                                                              \
    MPI_Allreduce(&bispec_result, &bispec_any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD); \
    MPI_Finalize();                                                                  \
    return bispec_any;                                                               \
  }
