#pragma once
// Deterministic test fields: a value per global mesh point from a counter-based hash, so the same
// field is produced at any rank count.
#include <mpi.h>

#include <array>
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

// The whole n^3 real field, on every rank, from each rank's padded rows: local row r holds the
// values at the global (x, y) = pencil(r), which is the slab's (local_0_start + r / n, r % n) for
// SlabFft and PrunedShellFft::pencil_of_row for the shell transform. A point no rank holds stays
// NaN and one held twice is summed, so a wrong mapping cannot compare equal.
template <class T, class Pencil>
std::vector<double> gather_real_field(const SlabField<T>& f, Pencil pencil, MPI_Comm comm) {
  const SlabLayout& l = f.layout();
  const std::ptrdiff_t n = l.n;
  std::vector<double> all(static_cast<std::size_t>(n * n * n), 0.0), held(all.size(), 0.0);
  for (std::ptrdiff_t row = 0; row < l.local_n0 * n; ++row) {
    const std::array<std::ptrdiff_t, 2> xy = pencil(row);
    for (std::ptrdiff_t z = 0; z < n; ++z) {
      const auto at = static_cast<std::size_t>((xy[0] * n + xy[1]) * n + z);
      all[at] += static_cast<double>(f.real()[row * l.nz_padded() + z]);
      held[at] += 1;
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, held.data(), static_cast<int>(held.size()), MPI_DOUBLE, MPI_SUM, comm);
  for (std::size_t i = 0; i < all.size(); ++i)
    if (held[i] == 0) all[i] = std::nan("");
  return all;
}

// The slab layout's pencil of a row (SlabFft's output).
inline auto slab_pencil(const SlabLayout& l) {
  return [l](std::ptrdiff_t row) {
    return std::array<std::ptrdiff_t, 2>{l.local_0_start + row / l.n, row % l.n};
  };
}

}  // namespace bispec::testing
