#pragma once
// P(k) in shells (docs/conventions.md: Estimators): P_b = V Σ_{n∈b} |δ_n|^2 / M_b − P_shot, k_eff the mean |k| of the modes;
// the cross power of two fields P_ab = V Σ_{n∈b} Re(a_n b_n^*) / M_b − P_shot likewise.
#include <mpi.h>

#include <vector>

#include "bispec/estimate/measurement.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/leg.hpp"

namespace bispec {

// `delta` holds δ_k (docs/conventions.md: Units and Fourier convention normalisation). Collective; the table is complete on every rank.
PowerSpectrumTable measure_power_spectrum(const SlabField<double>& delta, const Binning& binning, double p_shot,
                                          MPI_Comm comm);
// The cross power of `a` and `b` (the auto power when they are one field). Collective. With a mode
// weight w, P = V Σ w(n) Re(a_n b_n^*) / M_b − p_shot Σ w(n) / M_b (the white noise's share; the
// multipoles of docs/conventions.md: Redshift space).
PowerSpectrumTable measure_cross_power(const SlabField<double>& a, const SlabField<double>& b, const Binning& binning,
                                       double p_shot, MPI_Comm comm, const ModeWeight& weight = ModeWeight());
// The same under several mode weights in one pass over the modes: table w equals the call above with
// weights[w], value for value (the multipoles of every order from one sweep).
std::vector<PowerSpectrumTable> measure_cross_power(const SlabField<double>& a, const SlabField<double>& b,
                                                    const Binning& binning, double p_shot, MPI_Comm comm,
                                                    const std::vector<ModeWeight>& weights);

// The bins of `table` (measured with `p_shot` subtracted) whose power before the subtraction is below
// p_shot, and the k_eff of the first of them (0 if none). Bins without modes do not count.
struct ShotNoiseExcess {
  int bins = 0;
  double first_k = 0;
};
ShotNoiseExcess shot_noise_excess(const PowerSpectrumTable& table, double p_shot);

}  // namespace bispec
