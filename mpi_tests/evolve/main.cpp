#include "mpi_gtest_main.hpp"
BISPEC_MPI_GTEST_MAIN
