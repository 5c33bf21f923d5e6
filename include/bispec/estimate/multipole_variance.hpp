#pragma once
// Gaussian variances of the power and bispectrum multipoles (docs/conventions.md: Redshift space),
// from the measured multipoles of the shells: each mode's total power is the anisotropic
//   P_tot(k_b, μ) = P(k_b) + P_shot + Σ_{ℓ' > 0 measured} P_ℓ'(k_b) L_ℓ'(μ),
// and the variances are the Gaussian mode sums in the continuum limit of the shell (an average over
// μ) and of the bin's triangles (an average over the effective triangle's orientations):
//   P{ℓ}_var_gauss    = (2ℓ+1)² (2/M_b) ⟨L_ℓ(μ)² P_tot(k_b, μ)²⟩_μ,
//   B{ℓ}_{j}_var_gauss = (2ℓ+1)² (V/N_tri) Σ_σ ⟨L_ℓ(μ_j) L_ℓ(μ_σ(j)) Π_a P_tot(k_a, μ_a)⟩,
// σ the permutations of the legs within their shells (1, 2 or 6, as in var_gauss). For P_ℓ' = 0
// they are the real-space variances times (2ℓ+1)²⟨L_ℓ L_ℓ⟩: B0_1_var_gauss = var_gauss.
#include <array>
#include <vector>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/measurement.hpp"

namespace bispec {

// Fills xy's P{ℓ}_var_gauss, the cross power of inputs x and y, from the total powers of the three
// pairs: (2ℓ+1)² (1/M_b) ⟨L_ℓ(μ)² (P_tot,xx P_tot,yy + P_tot,xy²)⟩_μ, which is the auto-power's
// 2⟨L_ℓ² P_tot²⟩/M_b for x = y. Each table's P (shot noise subtracted), its P{ℓ'} (ℓ' > 0) where measured, and
// p_shot = {P_shot,xx, P_shot,yy, P_shot,xy} (0 for none); xy may be xx or yy.
void add_power_multipole_variances(PowerSpectrumTable& xy, const PowerSpectrumTable& xx,
                                   const PowerSpectrumTable& yy, const std::vector<int>& ells,
                                   const std::array<double, 3>& p_shot);

// Fills P{ℓ}_var_gauss for the ℓ in `ells` from table.P (shot noise subtracted, P_shot = p_shot,
// 0 when none was), its P{ℓ'} (ℓ' > 0) where measured, and n_modes.
void add_power_multipole_variances(PowerSpectrumTable& table, const std::vector<int>& ells, double p_shot);

// Fills B{ℓ}_{j}_var_gauss for every B{ℓ}_{j} column `table` has, from its rows (shells, effective
// sides in h/Mpc, N_tri), the shells' P_ℓ in `power` and p_shot as above; V = volume in (Mpc/h)³.
void add_bispectrum_multipole_variances(BispectrumTable& table, const std::vector<int>& ells,
                                        const PowerSpectrumTable& power, double p_shot, double volume);

// The same for a combination of inputs, legs a = 0, 1, 2 from inputs legs[a]: the pairing σ takes
// P_tot of the inputs of legs a and σ(a), P_{X_a X_σ(a)} + P_shot of the pair (docs/conventions.md:
// Redshift space).
void add_bispectrum_multipole_variances(BispectrumTable& table, const std::vector<int>& ells,
                                        const InputSpectra& inputs, const std::array<int, 3>& legs,
                                        double volume);

}  // namespace bispec
