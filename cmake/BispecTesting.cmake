# Test registration helpers (labels: unit, mpi, regression).
find_program(BISPEC_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})

# Flags every mpiexec call in tests needs on this kind of machine: root is allowed, and more ranks
# than cores are allowed (the 3-rank runs cover uneven slabs on a 2-core machine).
set(BISPEC_MPIEXEC_FLAGS --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE _bispec_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(_bispec_uid STREQUAL "0")
  list(APPEND BISPEC_MPIEXEC_FLAGS --allow-run-as-root)
endif()

# bispec_add_mpi_test(NAME target RANKS 1 2 3 [LABELS ...] [ARGS ...])
# Registers `target` once per rank count as NAME_npR.
function(bispec_add_mpi_test name target)
  cmake_parse_arguments(ARG "" "" "RANKS;LABELS;ARGS" ${ARGN})
  if(NOT ARG_RANKS)
    set(ARG_RANKS 1 2 3)
  endif()
  foreach(np IN LISTS ARG_RANKS)
    add_test(NAME ${name}_np${np}
             COMMAND ${BISPEC_MPIEXEC} ${BISPEC_MPIEXEC_FLAGS} -np ${np} $<TARGET_FILE:${target}> ${ARG_ARGS})
    # TIMEOUT: a rank left waiting in a collective (say, after another rank's failed assertion) fails
    # the test after 5 minutes instead of stalling the whole run; each takes 3-7 s on 2 cores.
    set_tests_properties(${name}_np${np} PROPERTIES LABELS "mpi;${ARG_LABELS}" PROCESSORS ${np} TIMEOUT 300
                         ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
  endforeach()
endfunction()
