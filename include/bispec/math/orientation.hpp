#pragma once
// A triangle of wavenumbers and its orientations against a line of sight: the cosines of its legs
// and the average over orientations by quadrature, used by the tree-level redshift-space model and
// by the Gaussian variances of the measured multipoles.
#include <cstddef>
#include <functional>

namespace bispec {

struct TriangleSides {
  double k1 = 0, k2 = 0, k3 = 0;
};

// cos θ12 = (k3² − k1² − k2²)/(2 k1 k2), the angle between k1 and k2 with k1 + k2 + k3 = 0
// (docs/conventions.md: Triangles). Sides that do not close by more than 1e-6 relative throw bispec::Error;
// round-off is clamped.
double cos_theta12(const TriangleSides& t);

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

// ⟨g⟩_μ = ½ ∫_{−1}^{1} g(μ) dμ, by `panels` panels of 8-point Gauss–Legendre (two are exact to
// degree 15 and accurate far beyond, to ~1e-7 at degree 16; eight to ~1e-11 at degree 24).
double average_over_cosine(const std::function<double(double)>& g, std::size_t panels = 2);

}  // namespace bispec
