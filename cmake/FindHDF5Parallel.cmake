# Finds the MPI-enabled HDF5 C library. On Debian that is libhdf5-openmpi-dev, installed beside the
# serial one under .../hdf5/openmpi; we look there first so the serial flavour is never picked.
# Defines HDF5Parallel::hdf5.
find_path(HDF5P_INCLUDE_DIR H5FDmpio.h
          PATH_SUFFIXES hdf5/openmpi include/hdf5/openmpi
          HINTS /usr/include/hdf5/openmpi)
find_library(HDF5P_LIB NAMES hdf5_openmpi hdf5
             HINTS /usr/lib/x86_64-linux-gnu/hdf5/openmpi /usr/lib/aarch64-linux-gnu/hdf5/openmpi
             PATH_SUFFIXES hdf5/openmpi)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(HDF5Parallel REQUIRED_VARS HDF5P_INCLUDE_DIR HDF5P_LIB)
if(HDF5Parallel_FOUND AND NOT TARGET HDF5Parallel::hdf5)
  add_library(HDF5Parallel::hdf5 UNKNOWN IMPORTED)
  set_target_properties(HDF5Parallel::hdf5 PROPERTIES IMPORTED_LOCATION ${HDF5P_LIB}
                        INTERFACE_INCLUDE_DIRECTORIES ${HDF5P_INCLUDE_DIR}
                        INTERFACE_COMPILE_DEFINITIONS H5_USE_110_API)
endif()
mark_as_advanced(HDF5P_INCLUDE_DIR HDF5P_LIB)
