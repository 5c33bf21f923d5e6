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

#include "bispec/theory/tree_level.hpp"

namespace bispec {

// Legendre polynomial L_ℓ(μ) for ℓ = 0, 2, 4 (throws bispec::Error for any other ℓ).
double legendre(int ell, double mu);

// P_ℓ(k) = (2ℓ+1)/2 ∫ dμ (1 + f μ²)² P(k) L_ℓ(μ) (Kaiser 1987; Hamilton 1992):
//   P_0 = (1 + 2f/3 + f²/5) P, P_2 = (4f/3 + 4f²/7) P, P_4 = (8f²/35) P.
struct KaiserMultipoles {
  double P0 = 0, P2 = 0, P4 = 0;
};
KaiserMultipoles kaiser_multipoles(double P_lin, double f);

// Redshift-space multipoles of one triangle: B[ℓ/2][j] = (2ℓ+1) ⟨B_s L_ℓ(μ_j)⟩ over orientations,
// ℓ = 0, 2, 4 and j = 0, 1, 2 the legs of sides k1, k2, k3 (B[0][j] is the same for every j).
struct RedshiftSpaceBispectrum {
  std::array<std::array<double, 3>, 3> B{};
  double monopole() const { return B[0][0]; }
};

// The triangle's orientation against the line of sight n̂: the cosines μ_j = k̂_j·n̂ of its three
// legs, from μ1 = cos ω and the azimuth φ of n̂ about k1, with k2 in the plane φ = 0.
struct LegCosines {
  double mu1 = 0, mu2 = 0, mu3 = 0;
};
LegCosines leg_cosines(const TriangleSides& t, double mu1, double phi);

// The average over the triangle's orientations, ⟨g⟩ = (1/4π) ∫_{−1}^{1} dμ1 ∫_0^{2π} dφ g ≈ Σ w g:
// calls visit(μ, w) at the nodes of `panels` panels of 8-point Gauss–Legendre in μ1 times
// `azimuths` trapezoid nodes in φ (the w sum to 1). One panel and A azimuths are exact for the
// polynomials in n̂ of degree ≤ min(15, A − 1).
void for_each_orientation(const TriangleSides& t, std::size_t panels, int azimuths,
                          const std::function<void(const LegCosines&, double)>& visit);

// ⟨g⟩_μ = ½ ∫_{−1}^{1} g(μ) dμ, by two panels of 8-point Gauss–Legendre (exact to degree 15 and
// accurate far beyond: the Legendre products of the multipoles' variances have degree ≤ 16).
double average_over_cosine(const std::function<double(double)>& g);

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
  // exact for the polynomial of degree ≤ 12 in n̂ that B_s L_4 is.
  RedshiftSpaceBispectrum multipoles(const TriangleSides& t) const;

  double growth_rate() const { return f_; }

 private:
  const TreeLevelModel& real_space_;
  const LinearPower& power_;
  double z_, f_;
};

}  // namespace bispec
