#pragma once
// Legendre polynomials of the multipoles (docs/conventions.md: Redshift space).

namespace bispec {

// Legendre polynomial L_ℓ(μ) for any ℓ ≥ 0, by Bonnet's recursion (throws bispec::Error for ℓ < 0).
double legendre(int ell, double mu);

}  // namespace bispec
