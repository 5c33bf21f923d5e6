# Finds FFTW3 (double and float) with its MPI libraries, as Debian installs them
# (libfftw3-dev + libfftw3-mpi-dev). Defines FFTW3::fftw3, FFTW3::fftw3f, FFTW3::fftw3_mpi,
# FFTW3::fftw3f_mpi, and the OpenMP-threaded FFTW3::fftw3_omp, FFTW3::fftw3f_omp.
find_path(FFTW3_INCLUDE_DIR fftw3-mpi.h)
find_library(FFTW3_LIB fftw3)
find_library(FFTW3F_LIB fftw3f)
find_library(FFTW3_MPI_LIB fftw3_mpi)
find_library(FFTW3F_MPI_LIB fftw3f_mpi)
find_library(FFTW3_OMP_LIB fftw3_omp)
find_library(FFTW3F_OMP_LIB fftw3f_omp)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(FFTW3 REQUIRED_VARS FFTW3_INCLUDE_DIR FFTW3_LIB FFTW3F_LIB
                                                      FFTW3_MPI_LIB FFTW3F_MPI_LIB FFTW3_OMP_LIB FFTW3F_OMP_LIB)
if(FFTW3_FOUND AND NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3 PROPERTIES IMPORTED_LOCATION ${FFTW3_LIB}
                        INTERFACE_INCLUDE_DIRECTORIES ${FFTW3_INCLUDE_DIR})
  add_library(FFTW3::fftw3f UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3f PROPERTIES IMPORTED_LOCATION ${FFTW3F_LIB}
                        INTERFACE_INCLUDE_DIRECTORIES ${FFTW3_INCLUDE_DIR})
  add_library(FFTW3::fftw3_mpi UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3_mpi PROPERTIES IMPORTED_LOCATION ${FFTW3_MPI_LIB}
                        INTERFACE_LINK_LIBRARIES FFTW3::fftw3)
  add_library(FFTW3::fftw3f_mpi UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3f_mpi PROPERTIES IMPORTED_LOCATION ${FFTW3F_MPI_LIB}
                        INTERFACE_LINK_LIBRARIES FFTW3::fftw3f)
  add_library(FFTW3::fftw3_omp UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3_omp PROPERTIES IMPORTED_LOCATION ${FFTW3_OMP_LIB}
                        INTERFACE_LINK_LIBRARIES FFTW3::fftw3)
  add_library(FFTW3::fftw3f_omp UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3f_omp PROPERTIES IMPORTED_LOCATION ${FFTW3F_OMP_LIB}
                        INTERFACE_LINK_LIBRARIES FFTW3::fftw3f)
endif()
mark_as_advanced(FFTW3_INCLUDE_DIR FFTW3_LIB FFTW3F_LIB FFTW3_MPI_LIB FFTW3F_MPI_LIB FFTW3_OMP_LIB FFTW3F_OMP_LIB)
