#pragma once
// Symmetrised standard-PT kernels F_n, G_n (n ≤ 4) for Einstein–de Sitter growth (paper eq. 11),
// from the recursion of Goroff et al. (1986) and Jain & Bertschinger (1994, eqs. 10–11; Bernardeau
// et al. 2002 eq. 43), with α(a, b) = (a+b)·a / a², β(a, b) = |a+b|² a·b / (2 a² b²):
//   F_n = Σ_m G_m(q1..qm) [(2n+1) α(k_a, k_b) F_{n−m}(q_{m+1}..qn) + 2 β(k_a, k_b) G_{n−m}] / ((2n+3)(n−1)),
//   G_n = Σ_m G_m(q1..qm) [3 α(k_a, k_b) F_{n−m} + 2n β(k_a, k_b) G_{n−m}] / ((2n+3)(n−1)),
// symmetrised by summing over the subsets A of the arguments (the first m) with weight m!(n−m)!/n!
// instead of over all n! orders. A subset of two or more vectors summing to zero has F = G = 0 (the
// kernels vanish as k² when the total momentum k → 0), which also avoids the 0/0 of α and β there.
#include <array>
#include <cstddef>

namespace bispec {

using Vec3 = std::array<double, 3>;
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 operator-(const Vec3& a) { return {-a[0], -a[1], -a[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct KernelPair {
  double F = 0, G = 0;
};

// The symmetrised F_n and G_n of the n = `count` (1..4) vectors q[0..count−1].
KernelPair symmetric_kernels(const Vec3* q, std::size_t count);

double kernel_f2(const Vec3& a, const Vec3& b);
double kernel_f3(const Vec3& a, const Vec3& b, const Vec3& c);
double kernel_f4(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace bispec
