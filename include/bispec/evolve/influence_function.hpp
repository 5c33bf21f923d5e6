#pragma once
// The Fourier-space pieces of a particle-mesh force (docs/conventions.md: Evolution; the candidates
// compared in docs/evolve.md): the gradient operator D(k), the influence function G(k) (the Green's
// function of the mesh potential, ψ_k = G(k) (3/2) Ωm δ_k, F_k = i D(k) ψ_k), and where the mesh sits
// against the particles' frame. `bispec evolve` uses PmKernel{} (the defaults below); the others exist
// to measure the choice (bench/pm_force_error.cpp, mpi_tests/evolve/test_linear_growth.cpp).
#include <cstddef>
#include <string>
#include <vector>

namespace bispec {

enum class PmGradient {
  TwoPoint,   // D H = sin(kH): the stencil [ψ(x+H) − ψ(x−H)] / (2H)
  FourPoint,  // D H = [8 sin(kH) − sin(2kH)] / 6: FastPM's stencil (Feng et al. 2016, §2.2)
  Spectral,   // D = k, zero on the Nyquist plane of its axis (three inverse transforms)
};

enum class PmPotential {
  Exact,       // G = 1/k², with `windows` CIC windows divided out
  SevenPoint,  // G = 1/Σ_d (2/H)² sin²(k_d H/2), the inverse of the 7-point Laplacian, likewise
  Optimal,     // Hockney & Eastwood (1988, eq. 8-22) for CIC assignment and interpolation with D(k)
};

struct PmKernel {
  double mesh_shift = 0.5;  // cells: a particle at x is assigned and interpolated as if at x + shift H
  PmGradient gradient = PmGradient::TwoPoint;
  PmPotential potential = PmPotential::SevenPoint;
  int windows = 0;  // CIC windows W = Π_d sinc²(k_d H/2) divided out of G (Exact, SevenPoint)
  // c of the factor 1 + c τ(k) on G, τ = 2 Σ_{d<e} s_d s_e / Σ_d s_d with s_d = 4 sin²(k_d H/2)
  // (≈ 2 Σ_{d<e} k_d² k_e² H² / k²): zero along the axes and on the Nyquist planes' centres, it
  // cancels the (kH)² anisotropy of the force on a lattice (docs/conventions.md: Evolution).
  double anisotropy = 0.5;

  std::string label() const;  // e.g. "2-pt gradient, 7-pt Laplacian, 0 windows, tau 0.5, shift 0.5"
};

// A kernel by name, for the comparisons of docs/evolve.md (bench/pm_force_error.cpp and the growth
// test's candidates): "chosen" (the default above), "fastpm" (FastPM's 1_4: mesh on the lattice, exact
// 1/k², four-point gradient, no window), "previous" (four-point, 1/k², one window, half-cell shift), or
// "GRADIENT:POTENTIAL:WINDOWS:TAU:SHIFT" with GRADIENT 2pt|4pt|spectral and POTENTIAL exact|7pt|optimal.
// Throws Error("PM kernel") for anything else.
PmKernel pm_kernel_from_spec(const std::string& spec);

// D(k) H along one axis for the integer mode n (signed or not) of an m-point axis.
double gradient_kernel(PmGradient gradient, std::ptrdiff_t n, std::ptrdiff_t m);

// G(k) / H² for the signed integer modes (nx, ny, nz) of an m³ mesh; 0 at k = 0.
class InfluenceFunction {
 public:
  InfluenceFunction(std::ptrdiff_t mesh, const PmKernel& kernel);
  double operator()(std::ptrdiff_t nx, std::ptrdiff_t ny, std::ptrdiff_t nz) const;

 private:
  double optimal(std::ptrdiff_t nx, std::ptrdiff_t ny, std::ptrdiff_t nz) const;

  std::ptrdiff_t m_;
  PmKernel kernel_;
  // Per axis, indexed by n mod m: w = kH, the CIC window sinc²(w/2), s = 4 sin²(w/2), D H.
  std::vector<double> w_, window_, s_, d_;
};

}  // namespace bispec
