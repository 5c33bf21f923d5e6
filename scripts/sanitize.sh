#!/usr/bin/env bash
# Builds the unit and MPI tests with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
# (-O1 -g, asserts on) and runs them (ctest -L 'unit|mpi'). Any report fails the run. The tests took
# 404 s on a 2-core machine at load 7 (unit 82 s, MPI at 1/2/3 ranks 38/153/130 s); the build is a
# second full build of the library. Usage: bash scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
start=$SECONDS
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBISPEC_SANITIZE=ON -DBISPEC_BUILD_BENCH=OFF -DBISPEC_BUILD_PYTHON=OFF > /dev/null
cmake --build build-asan -j"$(nproc)" --target bispec_unit_tests bispec_mpi_tests
built=$SECONDS
# Leak checking is off: Open MPI (and the hwloc/PMIx libraries under it) keep allocations from
# MPI_Init to the process's end on purpose and LeakSanitizer reports them in every test, none of
# them ours; our own handles are RAII types whose destruction the tests exercise. Every other
# AddressSanitizer error (overflow, use after free, double free) still aborts the test.
export ASAN_OPTIONS=detect_leaks=0
# halt_on_error: the first undefined behaviour stops the test with a stack trace (the build also
# has -fno-sanitize-recover=undefined).
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The unit and MPI suites only: the regression scripts and the PM growth run test the same code
# end to end at a cost the sanitizer would multiply.
ctest --test-dir build-asan -L 'unit|mpi' -LE regression --output-on-failure
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
