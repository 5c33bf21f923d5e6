#!/usr/bin/env bash
# ctest's downstream test: installs the build into a temporary prefix (`cmake --install`), configures
# and builds tests/downstream against it with find_package(bispec), and runs the consumer.
# Usage: bash run.sh BUILD_DIR CMAKE_COMMAND C_COMPILER CXX_COMPILER
set -euo pipefail
build=$1 cmake=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/bispec"
test -f "$work/prefix/include/bispec/pipeline/measure.hpp"
"$cmake" -S "$here" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER="$3" -DCMAKE_CXX_COMPILER="$4" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer"
