#pragma once
// Eigen's dense module for the Fisher forecast. GCC 12 reports a false -Wmaybe-uninitialized inside
// Eigen's AVX-512 matrix-vector kernels (built with -march=native); the intrinsics headers are
// pulled in here first, inside a region where that one warning is off, so that the build stays clean
// without hiding it in bispec's own code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
