#pragma once
// The primordial bispectrum B0 averaged over each triangle bin's fundamental triangles
// (docs/conventions.md: Theory, "Bin-averaged B0"), the prediction a measured bin estimates:
//   B0_bin(i,j,l) = Σ_{q1∈i, q2∈j, q3∈l, q1+q2+q3=0} B0(q1, q2, q3) / N_tri.
// With B0 = M1 M2 M3 B_Φ and B_Φ a sum of separable terms (math/primordial_templates.hpp), each term
// is one product of unit shells weighted by w_a(q) = M(q) P_φ(q)^{a/3}, summed by the estimator's own
// kernel (estimate/bispectrum.hpp) on a grid large enough that no triangle aliases.
#include <mpi.h>

#include <vector>

#include "bispec/math/primordial_templates.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/theory/linear_power.hpp"

namespace bispec {

// B0_bin in (Mpc/h)^6 for every triangle of `binning` (its box and edges; its ngrid is replaced by
// the smallest FFT-friendly grid above 3 kmax/k_f). Where a bin triple holds no fundamental triangle
// the value is NaN or round-off: callers blank those rows by their count. Collective; the result is complete
// on every rank.
std::vector<double> bin_averaged_primordial(const LinearPower& power, double z, double fnl,
                                            PrimordialTemplate shape, const Binning& binning,
                                            const std::vector<Triangle>& triangles, MPI_Comm comm);

}  // namespace bispec
