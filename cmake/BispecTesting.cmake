# Test registration helpers (labels: unit, mpi, regression, python).
#
# MPI tests start through FindMPI's launcher variables, so any MPI and launcher works:
#   MPIEXEC_EXECUTABLE NUMPROC_FLAG N MPIEXEC_PREFLAGS PROGRAM MPIEXEC_POSTFLAGS ARGS
# e.g. -DMPIEXEC_EXECUTABLE=$(which srun) -DMPIEXEC_NUMPROC_FLAG=-n for SLURM, or MPICH's mpiexec.
# Only when the MPI is Open MPI are its flags added (more ranks than cores, for the 3-rank runs of
# uneven slabs on a 2-core machine; and running as root, as in CI containers).
if(NOT MPIEXEC_EXECUTABLE)
  message(FATAL_ERROR "no MPI launcher found; set -DMPIEXEC_EXECUTABLE=/path/to/mpiexec (or srun)")
endif()
set(BISPEC_MPIEXEC ${MPIEXEC_EXECUTABLE})

set(_bispec_open_mpi OFF)
if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI")
  set(_bispec_open_mpi ON)
else()
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _bispec_mpiexec_version
                  ERROR_VARIABLE _bispec_mpiexec_version TIMEOUT 20 RESULT_VARIABLE _bispec_mpiexec_status)
  if(_bispec_mpiexec_status EQUAL 0 AND _bispec_mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(_bispec_open_mpi ON)
  endif()
endif()
set(BISPEC_MPIEXEC_PREFLAGS ${MPIEXEC_PREFLAGS})
set(BISPEC_MPI_TEST_ENVIRONMENT "")
if(_bispec_open_mpi)
  list(APPEND BISPEC_MPIEXEC_PREFLAGS --oversubscribe)
  execute_process(COMMAND id -u OUTPUT_VARIABLE _bispec_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_bispec_uid STREQUAL "0")
    list(APPEND BISPEC_MPIEXEC_PREFLAGS --allow-run-as-root)
  endif()
  # The tests run on one node: shared memory only (pml ob1 over btl self,vader) and singletons that
  # start no daemon. Probing the network transports otherwise costs each process 0.3-0.4 s, which
  # hundreds of short end-to-end runs pay.
  set(BISPEC_MPI_TEST_ENVIRONMENT
      "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl_vader_single_copy_mechanism=none"
      "OMPI_MCA_pml=ob1;OMPI_MCA_btl=self,vader;OMPI_MCA_ess_singleton_isolated=1")
endif()
message(STATUS "MPI tests: ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} N ${BISPEC_MPIEXEC_PREFLAGS} PROGRAM "
               "${MPIEXEC_POSTFLAGS} (Open MPI: ${_bispec_open_mpi})")

# The end-to-end scripts start ranks as `LAUNCHER -np N PROGRAM ARGS`; this launcher turns that into
# the command above.
string(REPLACE ";" " " _bispec_pre "${BISPEC_MPIEXEC_PREFLAGS}")
string(REPLACE ";" " " _bispec_post "${MPIEXEC_POSTFLAGS}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/bispec-mpiexec.in ${PROJECT_BINARY_DIR}/bispec-mpiexec @ONLY)
set(BISPEC_MPI_LAUNCHER ${PROJECT_BINARY_DIR}/bispec-mpiexec)

# bispec_add_mpi_test(NAME target RANKS 1 2 3 [LABELS ...] [ARGS ...])
# Registers `target` once per rank count as NAME_npR.
function(bispec_add_mpi_test name target)
  cmake_parse_arguments(ARG "" "" "RANKS;LABELS;ARGS" ${ARGN})
  if(NOT ARG_RANKS)
    set(ARG_RANKS 1 2 3)
  endif()
  # Sanitized builds run several times slower (scripts/sanitize.sh).
  set(timeout 300)
  if(BISPEC_SANITIZE)
    set(timeout 1200)
  endif()
  foreach(np IN LISTS ARG_RANKS)
    add_test(NAME ${name}_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${BISPEC_MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:${target}> ${MPIEXEC_POSTFLAGS} ${ARG_ARGS})
    # TIMEOUT: a rank left waiting in a collective (say, after another rank's failed assertion) fails
    # the test after 5 minutes instead of stalling the whole run; each takes 3-7 s on 2 cores.
    set_tests_properties(${name}_np${np} PROPERTIES LABELS "mpi;${ARG_LABELS}" PROCESSORS ${np} TIMEOUT ${timeout})
    if(BISPEC_MPI_TEST_ENVIRONMENT)
      set_tests_properties(${name}_np${np} PROPERTIES ENVIRONMENT "${BISPEC_MPI_TEST_ENVIRONMENT}")
    endif()
  endforeach()
endfunction()
