# The PM force on a displaced lattice against the fluid limit (docs/evolve.md), MPI only.
add_executable(bispec_pm_force_error pm_force_error.cpp)
target_link_libraries(bispec_pm_force_error PRIVATE bispec_core)
bispec_set_warnings(bispec_pm_force_error)

# Google Benchmark kernels (Debian's libbenchmark-dev). Build with -DBISPEC_BUILD_BENCH=ON.
find_package(benchmark REQUIRED)
add_executable(bispec_bench_kernels bench_kernels.cpp machine_limits.cpp triangle_sums_reference.cpp)
target_link_libraries(bispec_bench_kernels PRIVATE bispec_core benchmark::benchmark)
bispec_set_warnings(bispec_bench_kernels)

# What reading and exchanging a snapshot's positions cannot go below (bench/input_floors.sh).
add_executable(bispec_input_floors input_floors.cpp)
target_link_libraries(bispec_input_floors PRIVATE bispec_core)
bispec_set_warnings(bispec_input_floors)

# The PM force's particle passes against plain CIC interpolation and deposit (docs/performance.md).
add_executable(bispec_pm_step_floors pm_step_floors.cpp)
target_link_libraries(bispec_pm_step_floors PRIVATE bispec_core benchmark::benchmark)
bispec_set_warnings(bispec_pm_step_floors)
