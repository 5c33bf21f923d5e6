# The library bispec_core (the estimator, readers and writers, theory, initial conditions and
# evolution, combination, and the option parsing of measure, example and theory that the Python
# module shares), the application library bispec_app on top of it, and the thin program bispec.
# Every source is listed here; the configuration fails naming any src/**/*.cpp missing from the lists.
set(BISPEC_CORE_SOURCES
    assign/ghost_slab.cpp
    assign/interlace.cpp
    assign/mass_assignment.cpp
    assign/mass_assignment_scheme.cpp
    assign/window.cpp
    cli/option_table.cpp
    cli/options.cpp
    cli/theory_options.cpp
    combine/combine_members.cpp
    combine/combine_params.cpp
    combine/combined_hdf5.cpp
    combine/run_combine.cpp
    combine/run_shapes.cpp
    combine/shape_set_tables.cpp
    combine/shape_set_text.cpp
    combine/shape_sets.cpp
    combine/suite_pairing.cpp
    core/atomic_output.cpp
    core/collective.cpp
    core/file_status.cpp
    core/hdf5_handle.cpp
    core/log.cpp
    core/memory_reuse.cpp
    core/named_choice.cpp
    core/threads.cpp
    distribute/slab_exchange.cpp
    estimate/bispectrum.cpp
    estimate/columns.cpp
    estimate/line_of_sight_mean.cpp
    estimate/measurement.cpp
    estimate/multipole_variance.cpp
    estimate/multipole_orders.cpp
    estimate/multipoles.cpp
    estimate/power_spectrum.cpp
    estimate/triangle_geometry.cpp
    evolve/evolve_params.cpp
    evolve/fastpm_steps.cpp
    evolve/influence_function.cpp
    evolve/pm_evolution.cpp
    evolve/pm_force.cpp
    evolve/run_evolve.cpp
    example/demo_snapshot.cpp
    fft/fft_wisdom.cpp
    fft/pruned_shell_fft.cpp
    fft/slab_fft.cpp
    fft/transposed_slab_fft.cpp
    grid/slab_field.cpp
    grid/slab_layout.cpp
    ics/ics_params.cpp
    ics/initial_field.cpp
    ics/lpt.cpp
    ics/run_ics.cpp
    input/catalog_share.cpp
    input/gadget_binary_layout.cpp
    input/gadget_binary_reader.cpp
    input/gadget_group_reader.cpp
    input/gadget_hdf5_reader.cpp
    input/hdf5_columns_reader.cpp
    input/hdf5_header_fields.cpp
    input/input_choices.cpp
    input/input_format.cpp
    input/memory_input.cpp
    input/mesh_hdf5.cpp
    input/npy_reader.cpp
    input/particle_reader.cpp
    input/particle_share.cpp
    input/particle_stream.cpp
    input/text_catalog_reader.cpp
    math/legendre.cpp
    math/orientation.cpp
    math/primordial_templates.cpp
    output/gadget_binary_writer.cpp
    output/gadget_hdf5_parallel_writer.cpp
    output/gadget_hdf5_writer.cpp
    output/geometry_cache.cpp
    output/grid_binning.cpp
    output/measurement_writer.cpp
    output/triangle_rows_hdf5.cpp
    pipeline/density_field.cpp
    pipeline/measure.cpp
    pipeline/measure_assemble.cpp
    pipeline/measure_fields.cpp
    pipeline/measure_geometry.cpp
    pipeline/measure_params.cpp
    pipeline/measure_plan.cpp
    pipeline/measure_power.cpp
    pipeline/measure_source.cpp
    pipeline/measure_sums.cpp
    pipeline/measure_write.cpp
    pipeline/memory_estimate.cpp
    pipeline/redshift_space_positions.cpp
    shells/binning.cpp
    shells/leg.cpp
    shells/shell_choices.cpp
    shells/shell_fields.cpp
    shells/shell_grid.cpp
    shells/shell_modes.cpp
    theory/binned_tree_level.cpp
    theory/cosmology.cpp
    theory/kernels.cpp
    theory/linear_power.cpp
    theory/one_loop_bispectrum.cpp
    theory/one_loop_power.cpp
    theory/redshift_space.cpp
    theory/run_theory.cpp
    theory/theory_params.cpp
    theory/transfer.cpp
    theory/tree_level.cpp
    theory/triangle_sources.cpp
    triangles/cell_folding.cpp
    triangles/shell_groups.cpp
    triangles/triangle_sums.cpp
)
# The application on top of it: the subcommand dispatch and the options of the subcommands that
# only the program runs, the suite, the Fisher forecast and the figures.
set(BISPEC_APP_SOURCES
    cli/combine_options.cpp
    cli/commands.cpp
    cli/evolve_options.cpp
    cli/fisher_options.cpp
    cli/ics_options.cpp
    cli/shapes_options.cpp
    cli/suite_options.cpp
    fisher/covariance.cpp
    fisher/fisher_matrix.cpp
    fisher/fisher_output.cpp
    fisher/fisher_suite.cpp
    fisher/forecast.cpp
    fisher/run_fisher.cpp
    suite/plot_command.cpp
    suite/run_suite.cpp
    suite/suite_params.cpp
)
bispec_check_listed(${CMAKE_CURRENT_LIST_FILE} ${CMAKE_CURRENT_SOURCE_DIR} "**/*.cpp" ${BISPEC_CORE_SOURCES} ${BISPEC_APP_SOURCES} main.cpp
                    triangles/tile_kernel_avx512.cpp)

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/bispec/version.hpp
               @ONLY)

add_library(bispec_core STATIC ${BISPEC_CORE_SOURCES})
add_library(bispec::core ALIAS bispec_core)
# Exported as bispec::core (see the top-level install rules). Position-independent so that the Python
# module, a shared object, can link the same static library.
set_target_properties(bispec_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(bispec_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bispec_core PUBLIC MPI::MPI_CXX FFTW3::fftw3_mpi FFTW3::fftw3f_mpi
                                         FFTW3::fftw3_omp FFTW3::fftw3f_omp HDF5Parallel::hdf5
                                         OpenMP::OpenMP_CXX)
bispec_set_warnings(bispec_core)

# A portable build also compiles the triangle-sum kernel for AVX-512, used at run time on CPUs that
# have it (docs/building.md: CPU); a native build's kernel is already compiled for its CPU.
if(NOT BISPEC_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  check_cxx_compiler_flag(-mavx512f BISPEC_HAS_MAVX512F)
  if(BISPEC_HAS_MAVX512F)
    target_sources(bispec_core PRIVATE triangles/tile_kernel_avx512.cpp)
    set_source_files_properties(triangles/tile_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS -mavx512f)
    target_compile_definitions(bispec_core PRIVATE BISPEC_TILE_KERNEL_AVX512)
  endif()
endif()

# Exported as bispec::app, for a program that runs the subcommands (run_command_line).
add_library(bispec_app STATIC ${BISPEC_APP_SOURCES})
add_library(bispec::app ALIAS bispec_app)
set_target_properties(bispec_app PROPERTIES EXPORT_NAME app)
# Eigen (header-only) is public: the Fisher forecast's headers (bispec/fisher/) use its matrices.
target_link_libraries(bispec_app PUBLIC bispec_core Eigen3::Eigen)
# The suite's last log line names plot_suite.py in the source tree when the program is not installed.
set_source_files_properties(suite/plot_command.cpp PROPERTIES
                            COMPILE_DEFINITIONS BISPEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bispec_set_warnings(bispec_app)

add_executable(bispec main.cpp)
target_link_libraries(bispec PRIVATE bispec_app)
bispec_set_warnings(bispec)
