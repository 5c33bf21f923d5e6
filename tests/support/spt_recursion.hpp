#pragma once
// An independent reference for the SPT kernels in tests: the unsymmetrised F_n, G_n by the recursion
// of Jain & Bertschinger (1994) eqs. 10–11 (Bernardeau et al. 2002 eq. 43), written out without
// theory/kernels.cpp's subsets: α(a, b) = (a+b)·a / a², β(a, b) = |a+b|² a·b / (2 a² b²). A block of
// vectors summing to zero has F = G = 0 for n ≥ 2, which also avoids the 0/0 of α, β there.
#include <vector>

#include "bispec/theory/kernels.hpp"

namespace bispec::testing {

inline KernelPair spt_recursion(const std::vector<Vec3>& q) {
  const std::size_t n = q.size();
  if (n == 1) return {1.0, 1.0};
  Vec3 total = {0, 0, 0};
  double scale = 0;
  for (const Vec3& v : q) {
    total = total + v;
    scale += dot(v, v);
  }
  if (dot(total, total) < 1e-20 * scale) return {0.0, 0.0};
  double F = 0, G = 0;
  for (std::size_t m = 1; m < n; ++m) {
    const std::vector<Vec3> left(q.begin(), q.begin() + static_cast<long>(m)),
        right(q.begin() + static_cast<long>(m), q.end());
    Vec3 k1 = {0, 0, 0}, k2 = {0, 0, 0};
    for (const Vec3& v : left) k1 = k1 + v;
    for (const Vec3& v : right) k2 = k2 + v;
    const KernelPair a = spt_recursion(left), b = spt_recursion(right);
    if (a.G == 0 || (b.F == 0 && b.G == 0)) continue;
    const Vec3 k12 = k1 + k2;
    const double alpha = dot(k12, k1) / dot(k1, k1);
    const double beta = dot(k12, k12) * dot(k1, k2) / (2 * dot(k1, k1) * dot(k2, k2));
    const double nn = static_cast<double>(n);
    F += a.G / ((2 * nn + 3) * (nn - 1)) * ((2 * nn + 1) * alpha * b.F + 2 * beta * b.G);
    G += a.G / ((2 * nn + 3) * (nn - 1)) * (3 * alpha * b.F + 2 * nn * beta * b.G);
  }
  return {F, G};
}

}  // namespace bispec::testing
