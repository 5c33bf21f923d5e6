#pragma once
// Legendre polynomials of the multipoles (docs/conventions.md: Redshift space).

namespace bispec {

// Legendre polynomial L_ℓ(μ) for any ℓ ≥ 0, by Bonnet's recursion (throws bispec::Error for ℓ < 0).
double legendre(int ell, double mu);

// out[ℓ] = L_ℓ(μ) for ℓ = 0 ... ell_max (out holds ell_max + 1 values) from one run of the same
// recursion: each value has the bits of legendre(ℓ, μ).
void legendre_up_to(int ell_max, double mu, double* out);

}  // namespace bispec
