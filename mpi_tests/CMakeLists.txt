# GoogleTest suites under MPI: every mpi_tests/*.cpp goes into one binary, run at 1, 2 and 3 ranks.
find_package(GTest REQUIRED)
file(GLOB BISPEC_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bispec_mpi_tests ${BISPEC_MPI_TEST_SOURCES})
target_link_libraries(bispec_mpi_tests PRIVATE bispec_core GTest::gtest)
target_include_directories(bispec_mpi_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
bispec_set_warnings(bispec_mpi_tests)
bispec_add_mpi_test(mpi_tests bispec_mpi_tests RANKS 1 2 3)
