#pragma once
// Covariances of the data vector (P shells, then B triangles) of one realization, for the Fisher
// forecast (docs/fisher.md: Covariance): the Gaussian prediction, the sample covariance of the
// fNL = 0 realizations with the Hartlap factor, and the sample one shrunk towards the Gaussian one.
#include <string>

#include "bispec/fisher/eigen_dense.hpp"

namespace bispec {

enum class CovarianceKind { gaussian, sample, shrinkage };

std::string to_string(CovarianceKind kind);
// "gaussian", "sample" or "shrinkage"; Error listing them otherwise.
CovarianceKind parse_covariance_kind(const std::string& name);

// Unbiased sample covariance (N − 1 in the denominator) of the rows of `samples` (N × p), N >= 2.
Eigen::MatrixXd sample_covariance(const Eigen::MatrixXd& samples);

// Hartlap, Simon & Schneider (2007): (N − p − 2)/(N − 1) makes the inverse of a sample covariance
// of N realizations of p points unbiased; defined for N > p + 2 only (0 or less otherwise).
double hartlap_factor(int n_realizations, int n_points);

// The Schäfer & Strimmer (2005) optimal weight of a fixed target T (here diagonal, the Gaussian
// prediction), computed on the data divided by sqrt(T_ii) so that every point weighs alike:
//   w_r,ij = (x_ri − x̄_i)(x_rj − x̄_j),  S_ij = N/(N−1) mean_r w_r,ij,
//   Var(S_ij) = N/(N−1)³ Σ_r (w_r,ij − mean_r w_r,ij)²,
//   λ = Σ_ij Var(S_ij) / Σ_ij (S_ij − T_ij)²,  clipped to [0, 1];
// C = λ T + (1 − λ) S (docs/fisher.md: Covariance). `target_diagonal` holds T_ii > 0.
double shrinkage_weight(const Eigen::MatrixXd& samples, const Eigen::VectorXd& target_diagonal);

}  // namespace bispec
