#pragma once
// Multipoles about a line of sight (docs/conventions.md: Redshift space): P_ell(k) =
// (2 ell + 1) V <|δ_n|^2 L_ell(mu_n)>_shell − shot, and B_ell with L_ell(mu) on sorted leg j,
// B_ell^(j) = (2 ell + 1) V^2 Σ L_ell(mu_j) δ(q1) δ(q2) δ(q3) / N_tri − shot (Scoccimarro 2015),
// mu = n_los / |n|. The bispectrum multipoles are the estimator's triangle sums with one more mode
// weight on one leg (shells/leg.hpp).
#include <mpi.h>

#include <vector>

#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/measurement.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/leg.hpp"

namespace bispec {

// w(n) = L_ell(n_axis / |n|), axis 0, 1, 2 = x, y, z: even in n, so a leg may carry it.
ModeWeight legendre_weight(int ell, int axis);

// One bispectrum multipole: ell with L_ell on sorted leg `leg` (0, 1, 2 for i1, i2, i3).
struct MultipoleLeg {
  int ell = 0;
  int leg = 0;
};

// The weighted multipoles measured for `ells`: every leg for ell = 2, 4 (ell = 0 is B itself, L_0 = 1
// on any leg: B0_1 = B).
std::vector<MultipoleLeg> bispectrum_multipoles(const std::vector<int>& ells);

// The products (δ, δ, δ) with L_ell on the multipole's leg, one per element of `multipoles`.
std::vector<LegTriple> multipole_products(const SlabField<double>& delta, int axis,
                                          const std::vector<MultipoleLeg>& multipoles);

// Fills table.P0, P2, P4 for the ell in `ells` from δ_n: (2 ell + 1) V Σ |δ_n|^2 L_ell / M_b minus
// the white noise's (2 ell + 1) p_shot Σ L_ell / M_b. Collective.
void add_power_multipoles(PowerSpectrumTable& table, const SlabField<double>& delta, const Binning& binning,
                          double p_shot, int axis, const std::vector<int>& ells, MPI_Comm comm);

// Fills the B{ell}_{j} and B{ell}_{j}_shot columns of `table` (built by assemble_bispectrum from the
// same triangles and geometry): B0_1 = B if 0 is in `ells`, the others from mode_sums[m] =
// Σ L_ell(mu_j) δδδ of multipoles[m]; the shot noise uses the shot-noise-subtracted P_ell of `power`
// (add_power_multipoles; docs/conventions.md: Redshift space).
void add_bispectrum_multipoles(BispectrumTable& table, const std::vector<Triangle>& triangles,
                               const Binning& binning, const TriangleGeometry& geometry,
                               const std::vector<int>& ells, const std::vector<MultipoleLeg>& multipoles,
                               const std::vector<std::vector<double>>& mode_sums,
                               const PowerSpectrumTable& power, const ShotNoise& shot);

// The column of B{ell}_{j} (leg = j − 1) and of its shot noise.
std::vector<double> BispectrumTable::*bispectrum_multipole_column(int ell, int leg);
std::vector<double> BispectrumTable::*bispectrum_multipole_shot_column(int ell, int leg);
// The column of P{ell}.
std::vector<double> PowerSpectrumTable::*power_multipole_column(int ell);
// The columns of their Gaussian variances, B{ell}_{j}_var_gauss and P{ell}_var_gauss.
std::vector<double> BispectrumTable::*bispectrum_multipole_variance_column(int ell, int leg);
std::vector<double> PowerSpectrumTable::*power_multipole_variance_column(int ell);

}  // namespace bispec
