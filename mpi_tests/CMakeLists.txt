# GoogleTest suites under MPI: every mpi_tests/*.cpp goes into one binary, run at 1, 2 and 3 ranks.
find_package(GTest REQUIRED)
file(GLOB BISPEC_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bispec_mpi_tests ${BISPEC_MPI_TEST_SOURCES})
target_link_libraries(bispec_mpi_tests PRIVATE bispec_core GTest::gtest)
target_include_directories(bispec_mpi_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
bispec_set_warnings(bispec_mpi_tests)
bispec_add_mpi_test(mpi_tests bispec_mpi_tests RANKS 1 2 3)
# The report of a failure on rank 1 (a disabled test run on purpose) names the rank and the assertion.
add_test(NAME mpi_failure_report_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/failure_report.sh ${BISPEC_MPIEXEC} "${BISPEC_MPIEXEC_FLAGS}"
                 $<TARGET_FILE:bispec_mpi_tests>)
set_tests_properties(mpi_failure_report_np2 PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300
                     ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")

# The PM solver's linear-growth regression (tens of PM steps at 128^3): its own binary, at 2 ranks only.
file(GLOB BISPEC_EVOLVE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evolve/*.cpp)
add_executable(bispec_evolve_tests ${BISPEC_EVOLVE_TEST_SOURCES})
target_link_libraries(bispec_evolve_tests PRIVATE bispec_core GTest::gtest)
target_include_directories(bispec_evolve_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
bispec_set_warnings(bispec_evolve_tests)
bispec_add_mpi_test(evolve_growth bispec_evolve_tests RANKS 2 LABELS regression)
