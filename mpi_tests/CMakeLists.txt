# GoogleTest suites under MPI, in one binary run at 1, 2 and 3 ranks. Every source is listed; an
# mpi_tests/*.cpp missing from the list fails the configuration.
find_package(GTest REQUIRED)
set(BISPEC_MPI_TEST_SOURCES
    main.cpp
    test_assignment_mpi.cpp
    test_binned_tree_level.cpp
    test_catalog_readers.cpp
    test_cross_shot_noise.cpp
    test_direct_sum.cpp
    test_evolve.cpp
    test_failure_report.cpp
    test_fft_wisdom.cpp
    test_fisher.cpp
    test_fnl_templates.cpp
    test_gadget_binary_mpi.cpp
    test_gaussian_variance.cpp
    test_halo_matter_cross.cpp
    test_geometry_cache.cpp
    test_ics.cpp
    test_mesh_pipeline.cpp
    test_parallel_read.cpp
    test_parallel_writers.cpp
    test_power_only.cpp
    test_pruned_shell_fft.cpp
    test_rank_consistency.cpp
    test_rank_decisions.cpp
    test_shell_grid.cpp
    test_shell_groups.cpp
    test_redshift_space_measure.cpp
    test_catalog_velocities.cpp
    test_shot_noise_warning.cpp
    test_slab_layout.cpp
    test_streamed_particles.cpp
    test_threads.cpp
    test_weighted_shot_noise.cpp
)
bispec_check_listed(${CMAKE_CURRENT_LIST_FILE} ${CMAKE_CURRENT_SOURCE_DIR} "*.cpp" ${BISPEC_MPI_TEST_SOURCES})
add_executable(bispec_mpi_tests ${BISPEC_MPI_TEST_SOURCES})
target_link_libraries(bispec_mpi_tests PRIVATE bispec_app GTest::gtest)
target_include_directories(bispec_mpi_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
bispec_set_warnings(bispec_mpi_tests)
bispec_add_mpi_test(mpi_tests bispec_mpi_tests RANKS 1 2 3)
# The report of a failure on rank 1 (a disabled test run on purpose) names the rank and the assertion.
add_test(NAME mpi_failure_report_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/failure_report.sh ${BISPEC_MPI_LAUNCHER}
                 $<TARGET_FILE:bispec_mpi_tests>)
set_tests_properties(mpi_failure_report_np2 PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300
                     ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")

# The PM solver's linear-growth regression (tens of PM steps at 128^3): its own binary, at 2 ranks only.
set(BISPEC_EVOLVE_TEST_SOURCES
    evolve/main.cpp
    evolve/test_linear_growth.cpp
)
bispec_check_listed(${CMAKE_CURRENT_LIST_FILE} ${CMAKE_CURRENT_SOURCE_DIR} "evolve/*.cpp" ${BISPEC_EVOLVE_TEST_SOURCES})
add_executable(bispec_evolve_tests ${BISPEC_EVOLVE_TEST_SOURCES})
target_link_libraries(bispec_evolve_tests PRIVATE bispec_core GTest::gtest)
target_include_directories(bispec_evolve_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
bispec_set_warnings(bispec_evolve_tests)
bispec_add_mpi_test(evolve_growth bispec_evolve_tests RANKS 2 LABELS regression)
