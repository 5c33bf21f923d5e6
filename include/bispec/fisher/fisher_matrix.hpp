#pragma once
// The Fisher information of one parameter, F = dᵀ C⁻¹ d, and σ = F^{-1/2} (docs/fisher.md:
// Definitions), with the covariance's conditioning checked: C = D R D with D² = diag C, and R, the
// correlation matrix, is what is decomposed, so that P (Mpc/h)³ and B (Mpc/h)⁶ points of very
// different size do not make a well-posed problem look ill-conditioned.
#include <string>

#include "bispec/fisher/eigen_dense.hpp"

namespace bispec {

// Above this condition number (largest over smallest eigenvalue of the correlation matrix) the
// covariance is reported as ill-conditioned (docs/fisher.md: Conditioning).
constexpr double kIllConditioned = 1e6;

struct FisherValue {
  double information = 0;  // F, with the precision factor applied
  double sigma = 0;        // F^{-1/2}; +inf when F = 0
  double condition = 1;    // of the correlation matrix
};

// F = factor · dᵀ C⁻¹ d through the Cholesky factorisation (LLT) of R; the eigenvalues of R
// (SelfAdjointEigenSolver) give the condition number. Throws Error(where, ...) when C is singular:
// a diagonal element that is not > 0 and finite, a smallest eigenvalue of R at or below
// p · ε · the largest (not positive definite to working precision), or a failed factorisation.
// `what` says which covariance it is in that message ("the sample covariance of P+B at kmax = ...").
FisherValue fisher_information(const Eigen::VectorXd& derivative, const Eigen::MatrixXd& covariance,
                               double factor, const std::string& where, const std::string& what);

}  // namespace bispec
