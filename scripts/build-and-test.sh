#!/usr/bin/env bash
# Builds bispec and its benchmarks in build/ (Release) and runs every test suite (labels unit, mpi,
# regression).
# Installs missing Debian packages first. Exits non-zero if the build or any test fails.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBISPEC_BUILD_BENCH=ON  # the benchmarks are built (not run) so they keep compiling
cmake --build build -j"$(nproc)"
# Independent tests run side by side, as many at once as the machine has cores (each test says how
# many processors it takes).
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
