#pragma once
// The tree-level bispectrum averaged over each triangle bin's fundamental triangles
// (docs/conventions.md: Theory, "Bin averages"), the prediction a measured bin estimates:
//   X_bin(i,j,l) = Σ_{q1∈i, q2∈j, q3∈l, q1+q2+q3=0} X(q1, q2, q3) / N_tri,   X = B0, B112.
// Both are sums of separable terms: B0 = M1 M2 M3 B_Φ with B_Φ in powers of P_φ
// (math/primordial_templates.hpp), and B112 = 2 F2 P1 P2 + 2 perm. in powers of the sides
// (theory/tree_level.hpp). Each term is one product of unit shells weighted by a function of |q| on
// each leg, summed by the estimator's own kernel (estimate/bispectrum.hpp) on a grid large enough that
// no triangle aliases.
#include <mpi.h>

#include <vector>

#include "bispec/math/primordial_templates.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/theory/linear_power.hpp"

namespace bispec {

// (Mpc/h)^6, one value per triangle.
struct BinnedTreeLevel {
  std::vector<double> B0, B112;
};

// The bin averages at redshift z for every triangle of `binning` (its box and edges; its ngrid is
// replaced by the smallest FFT-friendly grid above 3 kmax/k_f), with B0 of `shape` at `fnl` (0 without
// computing it at fnl = 0). Where a bin triple holds no fundamental triangle the values are NaN or
// round-off: callers blank those rows by their count. The weighted shell fields held at once stay
// below `shell_field_budget` bytes per rank, in shell groups when all do not fit; an Error naming
// --bin-average when not even one bin of each of 3 groups fits. Collective; complete on every rank.
BinnedTreeLevel bin_averaged_tree_level(const LinearPower& power, double z, double fnl,
                                        PrimordialTemplate shape, const Binning& binning,
                                        const std::vector<Triangle>& triangles, MPI_Comm comm,
                                        double shell_field_budget = 2e9);

}  // namespace bispec
