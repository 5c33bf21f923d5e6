#pragma once
// Multipoles about a line of sight (docs/conventions.md: Redshift space): P_ell(k) =
// (2 ell + 1) V <Re(a_n b_n*) L_ell(mu_n)>_shell − shot, and B_ell with L_ell(mu) on sorted leg j,
// B_ell^(j) = (2 ell + 1) V^2 Σ L_ell(mu_j) a(q1) b(q2) c(q3) / N_tri − shot (Scoccimarro 2015),
// mu = n_los / |n|, for the fields a, b, c of the legs: one input's δ on all three for the
// auto-spectra, the inputs a combination names for a cross-spectrum. The bispectrum multipoles are
// the estimator's triangle sums with one more mode weight on one leg (shells/leg.hpp).
#include <mpi.h>

#include <array>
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

// The weighted multipoles measured for `ells`: every leg for ell > 0 (ell = 0 is B itself, L_0 = 1
// on any leg: B0_1 = B).
std::vector<MultipoleLeg> bispectrum_multipoles(const std::vector<int>& ells);

// The products (a, b, c) of the legs' fields `legs` with L_ell on the multipole's leg, one per
// element of `multipoles`.
std::vector<LegTriple> multipole_products(const std::array<const SlabField<double>*, 3>& legs, int axis,
                                          const std::vector<MultipoleLeg>& multipoles);
// The same for the auto-bispectrum: (δ, δ, δ).
std::vector<LegTriple> multipole_products(const SlabField<double>& delta, int axis,
                                          const std::vector<MultipoleLeg>& multipoles);

// Fills table's P{ell} for the ell in `ells` from the modes of a and b:
// (2 ell + 1) V Σ Re(a_n b_n*) L_ell / M_b minus the white noise's (2 ell + 1) p_shot Σ L_ell / M_b
// (p_shot the pair's, 0 for two tracers). Collective.
void add_power_multipoles(PowerSpectrumTable& table, const SlabField<double>& a, const SlabField<double>& b,
                          const Binning& binning, double p_shot, int axis, const std::vector<int>& ells,
                          MPI_Comm comm);
// The same for the auto-power of δ.
void add_power_multipoles(PowerSpectrumTable& table, const SlabField<double>& delta, const Binning& binning,
                          double p_shot, int axis, const std::vector<int>& ells, MPI_Comm comm);

// Fills the B{ell}_{j} and B{ell}_{j}_shot columns of `table` (built by assemble_bispectrum from the
// same triangles, geometry, inputs and legs): B0_1 = B if 0 is in `ells`, the others from
// mode_sums[m] = Σ L_ell(mu_j) abc of multipoles[m]; the shot noise has a term for every two legs
// on one tracer, with the shot-noise-subtracted P_ell of `inputs.power` (add_power_multipoles;
// docs/conventions.md: Redshift space). Legs a = 0, 1, 2 come from inputs legs[a].
void add_bispectrum_multipoles(BispectrumTable& table, const std::vector<Triangle>& triangles,
                               const Binning& binning, const TriangleGeometry& geometry,
                               const std::vector<int>& ells, const std::vector<MultipoleLeg>& multipoles,
                               const std::vector<std::vector<double>>& mode_sums, const InputSpectra& inputs,
                               const std::array<int, 3>& legs);
// The same for the auto-bispectrum of one input.
void add_bispectrum_multipoles(BispectrumTable& table, const std::vector<Triangle>& triangles,
                               const Binning& binning, const TriangleGeometry& geometry,
                               const std::vector<int>& ells, const std::vector<MultipoleLeg>& multipoles,
                               const std::vector<std::vector<double>>& mode_sums,
                               const PowerSpectrumTable& power, const ShotNoise& shot);

}  // namespace bispec
