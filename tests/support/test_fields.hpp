#pragma once
// Deterministic test fields: a value per global mesh point from a counter-based hash, so the same
// field is produced at any rank count.
#include <cmath>
#include <cstdint>
#include <vector>

#include "bispec/grid/slab_field.hpp"

namespace bispec::testing {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
inline double uniform01(std::uint64_t key) {
  return (static_cast<double>(splitmix64(key) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
// Standard normal from two hashed uniforms (Box–Muller).
inline double normal(std::uint64_t seed, std::uint64_t index) {
  const double u1 = uniform01(seed * 0x100000001b3ULL + 2 * index);
  const double u2 = uniform01(seed * 0x100000001b3ULL + 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// δ(x) = g(x) + a [g(x)^2 − 1]: white Gaussian noise g plus a local quadratic term that makes the
// bispectrum non-zero. Global value at (x, y, z).
inline double quadratic_field_value(std::uint64_t seed, int n, int x, int y, int z, double a) {
  const double g = normal(seed, (static_cast<std::uint64_t>(x) * n + y) * n + z);
  return g + a * (g * g - 1.0);
}

// The whole field in C order (for serial reference computations).
inline std::vector<double> quadratic_field(std::uint64_t seed, int n, double a) {
  std::vector<double> v(static_cast<std::size_t>(n) * n * n);
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) v[(static_cast<std::size_t>(x) * n + y) * n + z] = quadratic_field_value(seed, n, x, y, z, a);
  return v;
}

// This rank's slab of the same field, in the padded real layout.
inline void fill_quadratic_field(SlabField<double>& field, std::uint64_t seed, double a) {
  const SlabLayout& l = field.layout();
  field.fill_zero();
  const int n = static_cast<int>(l.n);
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        field.real()[l.real_index(xl, y, z)] =
            quadratic_field_value(seed, n, static_cast<int>(l.local_0_start + xl), y, z, a);
}

}  // namespace bispec::testing
