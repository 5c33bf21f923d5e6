// σ(fNL) against the largest k used (docs/fisher.md: kmax scan).
#include "bispec/fisher/forecast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/fisher/fisher_matrix.hpp"

namespace bispec {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Indices = std::vector<Eigen::Index>;

bool within(double k, double kmax) { return k <= kmax * (1 + 1e-9); }

// The points of data set `set` (0: P, 1: B, 2: P+B) whose largest bin centre is within kmax.
Indices points_of(const FisherSuite& s, int set, double kmax) {
  Indices indices;
  for (std::size_t i = 0; i < s.n_points(); ++i) {
    const bool is_power = i < s.n_power();
    if ((set == 0 && !is_power) || (set == 1 && is_power)) continue;
    if (within(s.point_k[i], kmax)) indices.push_back(static_cast<Eigen::Index>(i));
  }
  return indices;
}

Eigen::MatrixXd columns(const Eigen::MatrixXd& m, const Indices& indices) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(indices.size()));
  for (std::size_t c = 0; c < indices.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = m.col(indices[c]);
  return out;
}

Eigen::VectorXd entries(const Eigen::VectorXd& v, const Indices& indices) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(indices.size()));
  for (std::size_t c = 0; c < indices.size(); ++c) out(static_cast<Eigen::Index>(c)) = v(indices[c]);
  return out;
}

struct CovarianceChoice {
  Eigen::MatrixXd matrix;
  double factor = 1, weight = kNaN;
  bool usable = true;  // false: too few realizations for a sample covariance
};

// docs/fisher.md: Covariance.
CovarianceChoice covariance_of(const FisherSuite& s, CovarianceKind kind, const Indices& indices) {
  CovarianceChoice choice;
  const Eigen::VectorXd gaussian = entries(s.gaussian_variance, indices);
  const int n = s.n_realizations(), p = static_cast<int>(indices.size());
  switch (kind) {
    case CovarianceKind::gaussian:
      // Diagonal: the P-B cross terms (and the triangles' non-Gaussian couplings) are left out.
      choice.matrix = gaussian.asDiagonal();
      break;
    case CovarianceKind::sample:
      choice.factor = hartlap_factor(n, p);
      choice.usable = n > p + 2;
      if (choice.usable) choice.matrix = sample_covariance(columns(s.gaussian_samples, indices));
      break;
    case CovarianceKind::shrinkage: {
      const Eigen::MatrixXd samples = columns(s.gaussian_samples, indices);
      choice.weight = shrinkage_weight(samples, gaussian);
      choice.matrix = choice.weight * Eigen::MatrixXd(gaussian.asDiagonal()) +
                      (1 - choice.weight) * sample_covariance(samples);
      break;
    }
  }
  return choice;
}

std::vector<double> kmax_steps(const FisherSuite& s, double kmax_cap) {
  std::vector<double> k = s.point_k;
  std::sort(k.begin(), k.end());
  std::vector<double> steps;
  for (const double value : k) {
    if (kmax_cap > 0 && !within(value, kmax_cap)) break;
    if (steps.empty() || !within(value, steps.back())) steps.push_back(value);
  }
  return steps;
}

std::string kmax_text(double kmax) { return "kmax = " + short_number(kmax, 4) + " h/Mpc"; }

}  // namespace

Forecast forecast(const FisherSuite& s, CovarianceKind kind, double kmax_cap) {
  if (kind != CovarianceKind::gaussian && s.n_realizations() < 2)
    throw Error(s.first_gaussian_file, "one realization: a " + to_string(kind) +
                                           " covariance needs at least 2 (use --covariance gaussian)");
  Forecast out;
  out.covariance = kind;
  const std::vector<double> steps = kmax_steps(s, kmax_cap);
  if (steps.empty())
    throw Error(
        "--kmax",
        "is below the first bin centre (" +
            short_number(s.point_k.empty() ? 0 : *std::min_element(s.point_k.begin(), s.point_k.end()), 4) +
            " h/Mpc): no data point is left");
  const Eigen::VectorXd derivative =
      Eigen::VectorXd::Map(s.derivative.mean.data(), static_cast<Eigen::Index>(s.derivative.mean.size()));
  double first_unusable[3] = {kNaN, kNaN, kNaN}, first_ill[3] = {kNaN, kNaN, kNaN};
  double worst[3] = {0, 0, 0};
  for (const double kmax : steps) {
    ForecastStep step;
    step.kmax = kmax;
    for (int set = 0; set < 3; ++set) {
      step.sigma[set] = step.condition[set] = step.hartlap[set] = step.shrinkage[set] = kNaN;
      const Indices indices = points_of(s, set, kmax);
      if (set == 0) step.n_power = static_cast<int>(indices.size());
      if (set == 1) step.n_triangles = static_cast<int>(indices.size());
      if (indices.empty()) continue;
      const CovarianceChoice c = covariance_of(s, kind, indices);
      step.hartlap[set] = c.factor;
      step.shrinkage[set] = c.weight;
      if (!c.usable) {
        if (std::isnan(first_unusable[set])) first_unusable[set] = kmax;
        continue;
      }
      const std::string what = "the " + to_string(kind) + " covariance of " + data_set_name(set) + " at " +
                               kmax_text(kmax) + " (" + std::to_string(indices.size()) + " data point(s), " +
                               std::to_string(s.n_realizations()) + " realizations)";
      const FisherValue value =
          fisher_information(entries(derivative, indices), c.matrix, c.factor, s.first_gaussian_file, what);
      step.sigma[set] = value.sigma;
      step.condition[set] = value.condition;
      worst[set] = std::max(worst[set], value.condition);
      if (value.condition > kIllConditioned && std::isnan(first_ill[set])) first_ill[set] = kmax;
    }
    out.steps.push_back(step);
  }

  const Indices all = points_of(s, 2, steps.back());
  if (s.n_realizations() >= 2) out.sample = sample_covariance(columns(s.gaussian_samples, all));
  out.covariance_matrix = kind == CovarianceKind::sample ? out.sample : covariance_of(s, kind, all).matrix;

  for (int set = 0; set < 3; ++set) {
    if (!std::isnan(first_unusable[set]))
      out.notes.push_back("note: " + std::string(data_set_name(set)) + ": " +
                          std::to_string(s.n_realizations()) +
                          " realizations support a sample covariance of at most " +
                          std::to_string(std::max(0, s.n_realizations() - 3)) +
                          " points (N > p + 2); sigma is nan from " + kmax_text(first_unusable[set]) + " on");
    if (!std::isnan(first_ill[set]))
      out.warnings.push_back("warning: " + std::string(data_set_name(set)) + ": the " + to_string(kind) +
                             " covariance is ill-conditioned from " + kmax_text(first_ill[set]) +
                             " on: condition number up to " + short_number(worst[set], 3) + " (> " +
                             short_number(kIllConditioned, 3) +
                             "); sigma there rests on its smallest eigenvalues");
  }
  return out;
}

}  // namespace bispec
