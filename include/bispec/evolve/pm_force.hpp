#pragma once
// The particle-mesh force of `bispec evolve` (docs/conventions.md: Evolution): CIC deposit onto an
// M^3 mesh shifted by half a cell, Poisson's equation in Fourier space with one CIC window divided
// out, FastPM's four-point finite-difference gradient, and CIC interpolation back to the particles,
// in a periodic box.
#include <mpi.h>

#include <vector>

#include "bispec/fft/transposed_slab_fft.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/io/particles.hpp"

namespace bispec {

// The gradient kernel along one axis, in units of 1/H (H = L/M the mesh cell), for the integer mode
// n of an M-point axis: FastPM's four-point finite difference (Feng et al. 2016, §2.2),
// i k_eff H = i [8 sin(w) − sin(2w)] / 6 with w = 2π n / M, which is exact to O(w^5) and vanishes on
// the Nyquist plane, where the exact gradient i k jumps.
double fd_gradient_kernel(std::ptrdiff_t n, std::ptrdiff_t m);

// Wall seconds a PmForce spent in each part of compute(), summed over its calls (rank 0's are logged).
struct PmForceTimes {
  double deposit = 0;        // CIC assignment, ghost planes folded, δ = ρ/ρ̄ − 1
  double forward_fft = 0;    // δ(x) → δ_k
  double potential = 0;      // ψ_k = (3/2) Ωm δ_k / (W k²)
  double inverse_fft = 0;    // ψ_k → ψ(x)
  double ghosts = 0;         // ψ's ghost planes from their owners
  double interpolation = 0;  // the four-point gradient at the CIC nodes, interpolated to the particles
  double total() const { return deposit + forward_fft + potential + inverse_fft + ghosts + interpolation; }
};

// Plans once for a mesh and box; then gives the force at any particle set held on the owners of the
// mesh's x-planes (exchange_to_slab_owners with owners()).
class PmForce {
 public:
  // Collective. `omega_m` sets the source of Poisson's equation.
  PmForce(int mesh, double box, double omega_m, MPI_Comm comm);
  PmForce(const PmForce&) = delete;
  PmForce& operator=(const PmForce&) = delete;

  const SlabLayout& layout() const { return layout_; }
  const std::vector<int>& owners() const { return owners_; }

  // Collective. acc (3 per particle, resized) = F = −∇φ with ∇²φ = (3/2) Ωm δ in comoving Mpc/h,
  // time in 1/H0 (docs/conventions.md: Evolution): the force that, divided by a, accelerates the
  // canonical momentum p = a² dx/dt. δ is the CIC density contrast of `particles` (all of equal mass).
  void compute(const ParticleSet& particles, std::vector<double>& acc);

  // Bytes per rank the force holds (one mesh and six ghost planes), for the memory estimate.
  static double mesh_bytes(const SlabLayout& widest);

  const PmForceTimes& times() const { return times_; }

 private:
  MPI_Comm comm_;
  double box_, omega_m_;
  SlabLayout layout_;
  std::vector<int> owners_;
  SlabField<double> delta_;        // δ, then ψ_k, then ψ(x)
  TransposedSlabFft<double> fft_;  // the modes stay transposed between the two transforms
  PmForceTimes times_;
};

}  // namespace bispec
