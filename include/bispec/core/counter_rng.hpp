#pragma once
// A counter-based random stream: the deviate for element `index` of stream `seed` is a pure function
// of (seed, index), so a field drawn on a slab grid is the same at any rank count (docs/conventions.md: Initial conditions, "same
// seed => same φ for every fNL, any rank count").
#include <cmath>
#include <complex>
#include <cstdint>

namespace bispec {

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix with full avalanche.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in (0, 1): 53 random bits, offset by half a step so that 0 and 1 never occur.
inline double counter_uniform(std::uint64_t seed, std::uint64_t counter) {
  return (static_cast<double>(splitmix64(splitmix64(seed) ^ counter) >> 11) + 0.5) *
         (1.0 / 9007199254740992.0);
}

// Standard normal deviate number `index` of stream `seed` (Box–Muller on counters 2i and 2i+1).
inline double counter_normal(std::uint64_t seed, std::uint64_t index) {
  constexpr double two_pi = 6.283185307179586476925;
  const double u1 = counter_uniform(seed, 2 * index), u2 = counter_uniform(seed, 2 * index + 1);
  return std::sqrt(-2 * std::log(u1)) * std::cos(two_pi * u2);
}

// Two independent standard normal deviates from the same counters, as one complex number: Box–Muller's
// pair (r cos θ, r sin θ); the real part is counter_normal(seed, index). ⟨|z|²⟩ = 2.
inline std::complex<double> counter_complex_normal(std::uint64_t seed, std::uint64_t index) {
  constexpr double two_pi = 6.283185307179586476925;
  const double u1 = counter_uniform(seed, 2 * index), u2 = counter_uniform(seed, 2 * index + 1);
  return std::polar(std::sqrt(-2 * std::log(u1)), two_pi * u2);
}

}  // namespace bispec
