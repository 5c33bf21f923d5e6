#!/usr/bin/env bash
# Runs the libFuzzer harness of the Gadget binary parser for a bounded time (default 60 s), on a
# copy of the kept corpus so the repository's seeds stay as they are. A crash leaves its input in
# build-fuzz/crashes/ and makes this script fail; add such inputs to fuzz/corpus/gadget_binary so
# the unit tests replay them from then on. Needs clang with libFuzzer (Debian: clang, libclang-rt-dev).
# Usage: bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
if ! command -v clang++ > /dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-*.a > /dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang libclang-rt-dev
fi
cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build-fuzz -j"$(nproc)"
rm -rf build-fuzz/corpus build-fuzz/crashes
mkdir -p build-fuzz/corpus build-fuzz/crashes
cp fuzz/corpus/gadget_binary/* build-fuzz/corpus/
build-fuzz/fuzz_gadget_binary_layout -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 build-fuzz/corpus 2>&1 | tail -n 12
echo "fuzz: ${seconds} s without a crash; corpus now $(ls build-fuzz/corpus | wc -l) inputs"
