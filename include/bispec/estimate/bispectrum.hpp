#pragma once
// The FFT bispectrum estimator (paper eq. Best; docs/conventions.md: Estimators):
//   B(i,j,l) = V^2 Σ_{q1+q2+q3=0} Re(δ_q1 δ_q2 δ_q3) / N_tri − B_shot,
// with the triple sum done as Σ_x D_i(x) D_j(x) D_l(x) / N^3 over shell fields D_b.
#include <mpi.h>

#include <vector>

#include "bispec/core/measure_params.hpp"
#include "bispec/estimate/measurement.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

// Where this rank's bispectrum stage went (the stage split): planning the shell FFTs (FFTW's
// measurements on a cold run, reading its wisdom on a warm one), building the shell fields
// (allocating them, scattering the modes, their inverse FFTs) and the triangle-sum kernel.
struct BispectrumWork {
  double plan_seconds = 0, shell_seconds = 0, kernel_seconds = 0, kernel_flops = 0;
};

// Σ_{q1∈i,q2∈j,q3∈l, q1+q2+q3=0} δ_q1 δ_q2 δ_q3 for every triangle (no normalisation by N_tri or
// V), with shell fields stored in `precision`. Collective; the sums are complete on every rank.
// `group_size` > 0 holds at most 3 groups of that many shells at once (triangles/shell_groups.hpp).
// `work`, if given, receives this rank's split of the time. The shell transforms are planned as
// `planning` says.
std::vector<double> bispectrum_mode_sums(const SlabField<double>& delta, const Binning& binning,
                                         const ShellModes& shells, const std::vector<Triangle>& triangles,
                                         Precision precision, MPI_Comm comm, int group_size = 0,
                                         BispectrumWork* work = nullptr, const FftPlanning& planning = FftPlanning());

struct ShotNoise {
  bool poisson = false;
  double p_shot = 0;  // V / N_eff
  double nbar = 0;    // N_eff / V
};

// Builds the docs/conventions.md: Output file rows: B and B_shot, Q, P1..P3, var_gauss (paper eq. Bvariance), bin centres and
// the effective triangle, for the triangles with N_tri > 0.
BispectrumTable assemble_bispectrum(const std::vector<Triangle>& triangles, const Binning& binning,
                                    const TriangleGeometry& geometry, const std::vector<double>& mode_sums,
                                    const PowerSpectrumTable& power, const ShotNoise& shot);

}  // namespace bispec
