// Covariance estimates of the Fisher forecast (docs/fisher.md: Covariance).
#include "bispec/fisher/covariance.hpp"

#include <algorithm>

#include "bispec/core/error.hpp"

namespace bispec {

std::string to_string(CovarianceKind kind) {
  switch (kind) {
    case CovarianceKind::gaussian:
      return "gaussian";
    case CovarianceKind::sample:
      return "sample";
    case CovarianceKind::shrinkage:
      return "shrinkage";
  }
  return "gaussian";
}

CovarianceKind parse_covariance_kind(const std::string& name) {
  for (const CovarianceKind kind :
       {CovarianceKind::gaussian, CovarianceKind::sample, CovarianceKind::shrinkage})
    if (name == to_string(kind)) return kind;
  throw Error("'" + name + "' is not a covariance; choose gaussian, sample or shrinkage");
}

Eigen::MatrixXd sample_covariance(const Eigen::MatrixXd& samples) {
  const Eigen::MatrixXd centred = samples.rowwise() - samples.colwise().mean();
  return centred.transpose() * centred / static_cast<double>(samples.rows() - 1);
}

double hartlap_factor(int n_realizations, int n_points) {
  // Hartlap, Simon & Schneider (2007), eq. 17.
  return static_cast<double>(n_realizations - n_points - 2) / static_cast<double>(n_realizations - 1);
}

double shrinkage_weight(const Eigen::MatrixXd& samples, const Eigen::VectorXd& target_diagonal) {
  const auto n = static_cast<double>(samples.rows());
  const Eigen::Index p = samples.cols();
  const Eigen::VectorXd scale = target_diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd x = (samples.rowwise() - samples.colwise().mean()) * scale.asDiagonal();
  // Schäfer & Strimmer (2005), eqs. 10-11 and Table 1 (target D, here fixed), in standardised units
  // where the target is the identity.
  const Eigen::MatrixXd mean_w = x.transpose() * x / n;  // mean over r of w_r,ij
  double variance_sum = 0, distance_sum = 0;
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < p; ++j) {
      double spread = 0;
      for (Eigen::Index r = 0; r < samples.rows(); ++r) {
        const double w = x(r, i) * x(r, j) - mean_w(i, j);
        spread += w * w;
      }
      variance_sum += n / ((n - 1) * (n - 1) * (n - 1)) * spread;
      const double s = n / (n - 1) * mean_w(i, j);
      const double t = i == j ? 1.0 : 0.0;
      distance_sum += (s - t) * (s - t);
    }
  if (!(distance_sum > 0)) return 1.0;  // the sample equals the target: either will do
  return std::clamp(variance_sum / distance_sum, 0.0, 1.0);
}

}  // namespace bispec
