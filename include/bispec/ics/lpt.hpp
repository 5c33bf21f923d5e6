#pragma once
// Lagrangian perturbation theory displacements of an NP^3 particle lattice (docs/conventions.md: Initial conditions; Zel'dovich 1970;
// second order as in Crocce, Pueblas & Scoccimarro 2006, "2LPTic"):
//   x = q + D1 ψ1(q) + D2 ψ2(q),  ψ1 = −∇φ1 with ∇²φ1 = δ_L,  ψ2 = ∇φ2 with
//   ∇²φ2 = Σ_{i>j} [φ1,ii φ1,jj − (φ1,ij)²],  D2 ≈ −(3/7) D1² Ωm(z)^{−1/143},
// and peculiar velocities v = a H(z) [f1 D1 ψ1 + f2 D2 ψ2], f1 = dlnD1/dlna, f2 ≈ 2 Ωm(z)^{6/11}.
#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bispec/grid/slab_field.hpp"
#include "bispec/theory/cosmology.hpp"

namespace bispec {

// ψ1 (and ψ2 for order 2) on the lattice for the linear field δ_L whose modes are given: the
// displacement for D1 = 1, D2 = −3/7 before the Ωm correction (i.e. ψ2 is for D1 = 1 as well).
struct LptDisplacement {
  int order = 2;
  std::vector<SlabField<double>> psi1;  // 3 components, real space
  std::vector<SlabField<double>> psi2;  // 3 components for order 2, else empty
};

// Collective. `delta_modes`: δ_L(k) on the lattice's slab layout (docs/conventions.md: Units and Fourier convention amplitudes); `box` in Mpc/h.
// Modes on a Nyquist plane get no displacement (an odd derivative has no real counterpart there).
// How `order` displaces the lattice, for provenance labels: "Zel'dovich (1LPT)" or "2LPT".
inline std::string lpt_name(int order) { return order == 1 ? "Zel'dovich (1LPT)" : "2LPT"; }

LptDisplacement lpt_displacement(const SlabField<double>& delta_modes, double box, int order, MPI_Comm comm);

struct LatticeParticles {
  std::vector<double> pos;  // Mpc/h, wrapped into [0, box) (also after rounding to float)
  std::vector<float> vel;   // km/s, Gadget's u = v_pec / sqrt(a)
  std::uint64_t first = 0;  // lattice index of this rank's first particle: (ix NP + iy) NP + iz
  std::uint64_t n_total = 0;
};

// The growth factors that move the lattice to redshift z.
struct LptGrowth {
  double D1 = 1, D2 = -3.0 / 7.0;  // relative to the field `lpt_displacement` was given
  double f1 = 1, f2 = 2;
  double a = 1, hubble = 100;       // a = 1/(1+z); H(z) in km/s per Mpc/h
};
// D1 = D(z)/D(z_field) for a field given at z_field; the rest from the flat ΛCDM background at z.
LptGrowth lpt_growth(const CosmologyParams& cosmology, double z, double z_field);

// x wrapped into [0, box), and to 0 where it would round to box in single precision (a file stored in
// float would otherwise hold a coordinate outside the box).
inline double wrap_into_box(double x, double box) {
  x = std::fmod(x, box);
  if (x < 0) x += box;
  if (x >= box || static_cast<float>(x) >= static_cast<float>(box)) x = 0;
  return x;
}

// This rank's lattice planes displaced with `growth`: particle (ix, iy, iz) starts at q = (ix, iy, iz) L/NP.
LatticeParticles displace_lattice(const LptDisplacement& displacement, double box, const LptGrowth& growth);

}  // namespace bispec
