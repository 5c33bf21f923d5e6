#include "bispec/theory/kernels.hpp"

#include <cmath>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {

// Relative |Σq|² below which a block counts as summing to zero (F = G = 0, see kernels.hpp).
constexpr double kZeroTotal = 1e-20;

}  // namespace

KernelPair symmetric_kernels(const Vec3* q, std::size_t count) {
  if (count < 1 || count > 4) throw Error("symmetric_kernels: 1 <= n <= 4 vectors");
  const unsigned full = (1u << count) - 1;
  // Per subset (bit mask): total momentum, |total|², 1/|total|², Σ|q_i|², size and the kernels.
  Vec3 total[16];
  double total2[16], inverse2[16], scale[16];
  int size[16];
  KernelPair kern[16];
  total[0] = {0, 0, 0};
  scale[0] = 0;
  size[0] = 0;
  for (unsigned s = 1; s <= full; ++s) {
    const unsigned rest = s & (s - 1);  // s without its lowest member
    const auto i = static_cast<std::size_t>(__builtin_ctz(s));
    total[s] = total[rest] + q[i];
    scale[s] = scale[rest] + dot(q[i], q[i]);
    size[s] = size[rest] + 1;
    total2[s] = dot(total[s], total[s]);
    inverse2[s] = 1 / total2[s];
  }
  // m!(n−m)!/n! / ((2n+3)(n−1)) for n = 2..4 and m = |a| = 1..n−1.
  static constexpr double weight[5][4] = {{0, 0, 0, 0},
                                          {0, 0, 0, 0},
                                          {0, 1.0 / 2 / 7, 0, 0},
                                          {0, 1.0 / 3 / 18, 1.0 / 3 / 18, 0},
                                          {0, 1.0 / 4 / 33, 1.0 / 6 / 33, 1.0 / 4 / 33}};
  // Every proper subset of s is a smaller mask, so increasing masks see their parts first.
  for (unsigned s = 1; s <= full; ++s) {
    const int n = size[s];
    if (n == 1) {
      kern[s] = {1.0, 1.0};
      continue;
    }
    if (total2[s] <= kZeroTotal * scale[s]) {
      kern[s] = {0.0, 0.0};
      continue;
    }
    const double nn = n;
    double F = 0, G = 0;
    // Ordered splits s = a ∪ b, a the first m arguments (Jain & Bertschinger 1994 eqs. 10–11), with
    // α(a, b) = (a+b)·a/a² = 1 + a·b/a² and β(a, b) = |a+b|² a·b/(2 a² b²).
    for (unsigned a = (s - 1) & s; a != 0; a = (a - 1) & s) {
      const unsigned b = s & ~a;
      const KernelPair& ka = kern[a];
      const KernelPair& kb = kern[b];
      if (ka.G == 0 || (kb.F == 0 && kb.G == 0)) continue;
      const double ab = dot(total[a], total[b]);
      const double alpha = 1 + ab * inverse2[a];
      const double beta = 0.5 * total2[s] * ab * inverse2[a] * inverse2[b];
      const double w = weight[n][size[a]] * ka.G;
      F += w * ((2 * nn + 1) * alpha * kb.F + 2 * beta * kb.G);
      G += w * (3 * alpha * kb.F + 2 * nn * beta * kb.G);
    }
    kern[s] = {F, G};
  }
  return kern[full];
}

double kernel_f2(const Vec3& a, const Vec3& b) {
  // Closed form of the n = 2 recursion: F2 = 5/7 + (a·b/2)(1/a² + 1/b²) + (2/7)(a·b)²/(a² b²).
  const double ab = dot(a, b), a2 = dot(a, a), b2 = dot(b, b);
  return 5.0 / 7.0 + 0.5 * ab * (1 / a2 + 1 / b2) + 2.0 / 7.0 * ab * ab / (a2 * b2);
}

double kernel_f3(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 q[3] = {a, b, c};
  return symmetric_kernels(q, 3).F;
}

double kernel_f4(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 q[4] = {a, b, c, d};
  return symmetric_kernels(q, 4).F;
}

}  // namespace bispec
