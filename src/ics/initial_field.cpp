#include "bispec/ics/initial_field.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <tuple>
#include <vector>

#include "bispec/core/counter_rng.hpp"
#include "bispec/core/error.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace bispec {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// Multiplies every stored mode by factor(|k|), k in h/Mpc; the k = 0 mode is set to zero. The factor
// depends on |n|² only, so it is evaluated once per integer |n|² (3 (N/2)² + 1 values).
template <class Factor>
void scale_modes(SlabField<double>& field, double box, Factor factor) {
  const SlabLayout& l = field.layout();
  const double kf = kTwoPi / box;
  const std::ptrdiff_t half = l.n / 2;
  std::vector<double> by_n2(static_cast<std::size_t>(3 * half * half + 1), 0.0);
  for (std::size_t n2 = 1; n2 < by_n2.size(); ++n2) by_n2[n2] = factor(kf * std::sqrt(static_cast<double>(n2)));
  std::complex<double>* modes = field.modes();
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl) {
    const std::ptrdiff_t nx = signed_mode(l.local_0_start + xl, l.n);
    for (std::ptrdiff_t y = 0; y < l.n; ++y) {
      const std::ptrdiff_t ny = signed_mode(y, l.n);
      for (std::ptrdiff_t kz = 0; kz < l.nz_complex(); ++kz) {
        const auto n2 = static_cast<std::size_t>(nx * nx + ny * ny + kz * kz);
        modes[l.complex_index(xl, y, kz)] *= by_n2[n2];  // by_n2[0] = 0 removes the mean
      }
    }
  }
}

// The counter of mode n in the white noise's stream (docs/conventions.md: Initial conditions,
// "Phases"): each signed component offset by 2^20 into 21 bits, so the key depends on n alone, not on
// the grid, for |n_i| < 2^20.
std::uint64_t mode_key(std::ptrdiff_t nx, std::ptrdiff_t ny, std::ptrdiff_t nz) {
  constexpr std::ptrdiff_t offset = std::ptrdiff_t{1} << 20;
  return (static_cast<std::uint64_t>(nx + offset) << 42) | (static_cast<std::uint64_t>(ny + offset) << 21) |
         static_cast<std::uint64_t>(nz + offset);
}

}  // namespace

SlabField<double> white_noise_modes(const SlabLayout& layout, std::uint64_t seed) {
  const std::ptrdiff_t n = layout.n, half = n / 2;
  if (half >= (std::ptrdiff_t{1} << 20)) throw Error("--particles", "must be below 2^21 per side");
  // −n, except that a Nyquist component (N/2 ≡ −N/2) is its own negative.
  const auto negated = [half](std::ptrdiff_t c) { return c == half || c == -half ? c : -c; };
  const double complex_scale = 1.0 / std::sqrt(2.0 * std::pow(static_cast<double>(n), 3));
  const double real_scale = std::sqrt(2.0) * complex_scale;
  SlabField<double> field(layout);
  std::complex<double>* modes = field.modes();
  for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl) {
    const std::ptrdiff_t nx = signed_mode(layout.local_0_start + xl, n), px = negated(nx);
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const std::ptrdiff_t ny = signed_mode(y, n), py = negated(ny);
      for (std::ptrdiff_t nz = 0; nz <= half; ++nz) {
        const std::ptrdiff_t pz = negated(nz);
        std::complex<double>& w = modes[layout.complex_index(xl, y, nz)];
        if (px == nx && py == ny && pz == nz) {
          w = real_scale * counter_complex_normal(seed, mode_key(nx, ny, nz)).real();
        } else if (std::make_tuple(nz, ny, nx) > std::make_tuple(pz, py, px)) {
          w = complex_scale * counter_complex_normal(seed, mode_key(nx, ny, nz));
        } else {
          w = complex_scale * std::conj(counter_complex_normal(seed, mode_key(px, py, pz)));
        }
      }
    }
  }
  return field;
}

SlabField<double> primordial_potential_modes(const SlabLayout& layout, double box, std::uint64_t seed,
                                             double fnl, const LinearPower& power, MPI_Comm comm) {
  const std::ptrdiff_t n = layout.n;
  SlabField<double> field = white_noise_modes(layout, seed);

  // ⟨|w_k|²⟩ = 1/N³ for unit white noise, so √(P_φ N³/V) gives ⟨|φ_k|²⟩ = P_φ/V (docs/conventions.md: Units and Fourier convention and Initial conditions).
  const double cells = std::pow(static_cast<double>(n), 3), volume = box * box * box;
  scale_modes(field, box, [&](double k) { return std::sqrt(power.primordial_power(k) * cells / volume); });
  if (fnl == 0) return field;

  // Φ = φ + fNL (φ² − ⟨φ²⟩) is local in real space (docs/conventions.md: Initial conditions, paper eq. 1).
  const SlabFft<double> fft(field, comm, FFTW_ESTIMATE);
  fft.inverse(field);
  double sum_sq = 0;
  for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        const double phi = field.real()[layout.real_index(xl, y, z)];
        sum_sq += phi * phi;
      }
  MPI_Allreduce(MPI_IN_PLACE, &sum_sq, 1, MPI_DOUBLE, MPI_SUM, comm);
  const double mean_sq = sum_sq / cells;
  for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl)
    for (std::ptrdiff_t y = 0; y < n; ++y)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        double& phi = field.real()[layout.real_index(xl, y, z)];
        phi += fnl * (phi * phi - mean_sq);
      }
  forward_transform_normalised(field, comm);
  return field;
}

void apply_poisson_factor(SlabField<double>& modes, double box, const LinearPower& power, double z) {
  // M(k, z) = (2/3) k² T(k) D(z)/(Ωm H0²) (docs/conventions.md: Initial conditions): everything but k² T(k) is evaluated once.
  const double k_ref = 0.1;
  const double per_k2_transfer = power.poisson_factor(k_ref, z) / (k_ref * k_ref * power.transfer()(k_ref));
  scale_modes(modes, box, [&](double k) { return per_k2_transfer * k * k * power.transfer()(k); });
}

SlabField<double> real_space_copy(const SlabField<double>& modes, MPI_Comm comm) {
  SlabField<double> out(modes.layout());
  const SlabFft<double> fft(out, comm, FFTW_ESTIMATE);
  std::copy(modes.real(), modes.real() + modes.size(), out.real());
  fft.inverse(out);
  return out;
}

}  // namespace bispec
