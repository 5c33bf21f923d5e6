# Serial GoogleTest units (no mpirun): every tests/*.cpp goes into one binary.
find_package(GTest REQUIRED)
file(GLOB BISPEC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bispec_unit_tests ${BISPEC_UNIT_TEST_SOURCES})
target_link_libraries(bispec_unit_tests PRIVATE bispec_core GTest::gtest)
target_include_directories(bispec_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(bispec_unit_tests PRIVATE BISPEC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
bispec_set_warnings(bispec_unit_tests)
# The units still call MPI (one rank), so the binary has its own main that initialises it.
add_test(NAME unit_tests COMMAND bispec_unit_tests)
set_tests_properties(unit_tests PROPERTIES LABELS unit TIMEOUT 300)

# End-to-end command-line tests: every tests/regression/*.sh is run with the built program.
file(GLOB BISPEC_REGRESSION_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.sh)
foreach(script IN LISTS BISPEC_REGRESSION_SCRIPTS)
  get_filename_component(script_name ${script} NAME_WE)
  add_test(NAME regression_${script_name}
           COMMAND bash ${script} $<TARGET_FILE:bispec> ${BISPEC_MPIEXEC} "${BISPEC_MPIEXEC_FLAGS}")
  # A hung run fails after 10 minutes (the longest script takes under a minute on 2 cores).
  set_tests_properties(regression_${script_name} PROPERTIES LABELS regression PROCESSORS 2 TIMEOUT 600)
endforeach()
