// F = dᵀ C⁻¹ d on the correlation matrix (docs/fisher.md: Definitions and Conditioning).
#include "bispec/fisher/fisher_matrix.hpp"

#include <cmath>
#include <limits>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"

namespace bispec {

FisherValue fisher_information(const Eigen::VectorXd& derivative, const Eigen::MatrixXd& covariance,
                               double factor, const std::string& where, const std::string& what) {
  const Eigen::Index p = covariance.rows();
  const Eigen::VectorXd diagonal = covariance.diagonal();
  for (Eigen::Index i = 0; i < p; ++i)
    if (!(diagonal(i) > 0) || !std::isfinite(diagonal(i)))
      throw Error(where, what + " is singular: the variance of data point " + std::to_string(i) + " is " +
                             short_number(diagonal(i), 6) + " (not > 0)");
  // C = D R D, D = diag(C)^{1/2}: F = yᵀ R⁻¹ y with y = D⁻¹ d.
  const Eigen::VectorXd inverse_scale = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd correlation = inverse_scale.asDiagonal() * covariance * inverse_scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(correlation, Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) throw Error(where, what + ": its eigenvalues could not be computed");
  const double smallest = eigen.eigenvalues()(0), largest = eigen.eigenvalues()(p - 1);
  const double epsilon = std::numeric_limits<double>::epsilon();
  const auto singular = [&](const std::string& why) {
    return Error(where,
                 what + " is singular (" + why + "): smallest eigenvalue of its correlation matrix " +
                     short_number(smallest, 4) + ", largest " + short_number(largest, 4) +
                     "; use more realizations, fewer points (--kmax) or --covariance gaussian|shrinkage");
  };
  if (!(smallest > static_cast<double>(p) * epsilon * largest)) throw singular("not positive definite");
  const Eigen::LLT<Eigen::MatrixXd> cholesky(correlation);
  if (cholesky.info() != Eigen::Success) throw singular("the Cholesky factorisation failed");
  const Eigen::VectorXd y = inverse_scale.cwiseProduct(derivative);
  FisherValue value;
  value.condition = largest / smallest;
  value.information = factor * y.dot(cholesky.solve(y));
  value.sigma =
      value.information > 0 ? 1 / std::sqrt(value.information) : std::numeric_limits<double>::infinity();
  return value;
}

}  // namespace bispec
