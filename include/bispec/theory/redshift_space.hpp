#pragma once
// Tree-level redshift-space matter spectra along a fixed line of sight (docs/theory.md,
// "Redshift space"): Kaiser's (1987) multipoles of P, and the bispectrum from the redshift-space
// kernels of Scoccimarro, Couchman & Frieman (1999, ApJ 517, 531; "SCF99") with the local-fNL
// primordial term, projected on the Legendre polynomial of the cosine μ_j between the line of sight
// and one leg j of the triangle, averaged over the triangle's orientation. k in h/Mpc, P in (Mpc/h)³,
// B in (Mpc/h)⁶; f = dlnD/dlna at the model's redshift.
#include <array>
#include <cstddef>
#include <functional>

#include "bispec/estimate/multipole_orders.hpp"
#include "bispec/math/legendre.hpp"
#include "bispec/math/orientation.hpp"
#include "bispec/theory/tree_level.hpp"

namespace bispec {

// P_ℓ(k) = (2ℓ+1)/2 ∫ dμ (1 + f μ²)² P(k) L_ℓ(μ) (Kaiser 1987; Hamilton 1992) for every order of
// kMultipoleOrders: P_0 = (1 + 2f/3 + f²/5) P, P_2 = (4f/3 + 4f²/7) P, P_4 = (8f²/35) P, and 0 for
// ℓ > 4 ((1 + f μ²)² has degree 4 in μ).
double kaiser_multipole(int ell, double P_lin, double f);

// Redshift-space multipoles of one triangle: B[o][j] = (2ℓ+1) ⟨B_s L_ℓ(μ_j)⟩ over orientations, for
// ℓ = kMultipoleOrders[o] and j = 0, 1, 2 the legs of sides k1, k2, k3 (B[0][j] is the same for every j).
struct RedshiftSpaceBispectrum {
  std::array<std::array<double, 3>, kMultipoleOrders.size()> B{};
  double monopole() const { return B[0][0]; }
};

class RedshiftSpaceTreeModel {
 public:
  // f from power.background() at z; the real-space model supplies P_lin(z) and B0 (fNL, template).
  RedshiftSpaceTreeModel(const TreeLevelModel& real_space, const LinearPower& power, double z);

  // B_s(k1, k2, k3; μ1, μ2, μ3) = Z1(k1) Z1(k2) Z1(k3) B0 + [2 Z2(k1,k2) Z1(k1) Z1(k2) P1 P2 + 2 perm.],
  // with Z1 = 1 + f μ² and, for matter (b1 = 1, b2 = 0, SCF99 eq. 14),
  //   Z2(k1,k2) = F2 + f μ12² G2 + (f μ12 k12/2) [μ1/k1 (1 + f μ2²) + μ2/k2 (1 + f μ1²)],
  // k12 μ12 = k1 μ1 + k2 μ2 the line-of-sight component of k1 + k2.
  double at(const TriangleSides& t, const LegCosines& mu) const;
  // The orientation average by quadrature over μ1 (Gauss–Legendre) and φ (uniform): both rules are
  // exact for the polynomial of degree ≤ 14 in n̂ that B_s L_6 is (B_s has degree 8).
  RedshiftSpaceBispectrum multipoles(const TriangleSides& t) const;

  double growth_rate() const { return f_; }

 private:
  const TreeLevelModel& real_space_;
  const LinearPower& power_;
  double z_, f_;
};

}  // namespace bispec
