// The data vectors of a paired suite for the Fisher forecast (docs/fisher.md: Derivatives and
// Covariance): P shells then B triangles, per fNL = 0 member and per seed's ± pair.
#include <algorithm>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/fisher/forecast.hpp"

namespace bispec {

namespace {

// P shells then B triangles of one member.
Eigen::VectorXd data_vector(const Measurement& m) {
  const PowerSpectrumTable& p = m.power();
  const BispectrumTable& b = m.bispectrum();
  const std::size_t n_power = p.size(), n_triangles = b.size();
  Eigen::VectorXd x(static_cast<Eigen::Index>(n_power + n_triangles));
  for (std::size_t i = 0; i < n_power; ++i) x(static_cast<Eigen::Index>(i)) = p.P[i];
  for (std::size_t t = 0; t < n_triangles; ++t) x(static_cast<Eigen::Index>(n_power + t)) = b.B[t];
  return x;
}

// The Gaussian variance of each point (docs/conventions.md: Estimators): a shell holds n_modes/2
// independent complex modes (a mode and its negative are both counted), so Var P = 2 (P + P_shot)² /
// n_modes with the shot noise P subtracted added back; a triangle has var_gauss, which includes it.
Eigen::VectorXd gaussian_variance(const Measurement& m) {
  const PowerSpectrumTable& p = m.power();
  const BispectrumTable& b = m.bispectrum();
  const std::size_t n_power = p.size(), n_triangles = b.size();
  Eigen::VectorXd v(static_cast<Eigen::Index>(n_power + n_triangles));
  for (std::size_t i = 0; i < n_power; ++i) {
    const double total = p.P[i] + m.shot_noise;
    v(static_cast<Eigen::Index>(i)) = 2 * total * total / static_cast<double>(p.n_modes[i]);
  }
  for (std::size_t t = 0; t < n_triangles; ++t) v(static_cast<Eigen::Index>(n_power + t)) = b.var_gauss[t];
  return v;
}

MeanAndError columns_mean_and_error(const Eigen::MatrixXd& samples) {
  std::vector<std::vector<double>> values(static_cast<std::size_t>(samples.rows()));
  for (Eigen::Index r = 0; r < samples.rows(); ++r) {
    values[static_cast<std::size_t>(r)].resize(static_cast<std::size_t>(samples.cols()));
    Eigen::VectorXd::Map(values[static_cast<std::size_t>(r)].data(), samples.cols()) =
        samples.row(r).transpose();
  }
  return mean_and_error(values);
}

}  // namespace

FisherSuite fisher_suite(const std::vector<SuiteMemberFile>& members) {
  const PairedSuite paired = pair_suite_members(members);
  const PairedRealization& first = paired.realizations.front();
  if (!paired.has_minus)
    throw Error(members[first.plus].first,
                "no member with fnl = -" + short_number(paired.fnl, 12) +
                    ": the derivative [X(+f) - X(-f)] / 2f needs both partners of every seed");
  const Measurement& ref = members[first.gaussian].second;
  FisherSuite s;
  s.redshift = ref.redshift;
  s.fnl = paired.fnl;
  s.fnl_template = paired.fnl_template;
  s.box_size = ref.box_size;
  s.ngrid = ref.ngrid;
  s.dk = ref.dk, s.kmin = ref.kmin, s.kmax = ref.kmax;
  s.mas = ref.mas;
  s.interlacing = ref.interlacing;
  const PowerSpectrumTable& ref_power = ref.power();
  s.k_center = ref_power.k_center;
  s.k_eff = ref_power.k_eff;
  s.n_modes = ref_power.n_modes;
  s.triangles = ref.bispectrum();
  s.first_gaussian_file = members[first.gaussian].first;
  s.point_k = s.k_center;
  for (std::size_t t = 0; t < s.n_triangles(); ++t)
    s.point_k.push_back(std::max({s.triangles.k1[t], s.triangles.k2[t], s.triangles.k3[t]}));

  const auto n = static_cast<Eigen::Index>(paired.realizations.size());
  const auto p = static_cast<Eigen::Index>(s.n_points());
  s.gaussian_samples.resize(n, p);
  s.derivative_samples.resize(n, p);
  s.gaussian_variance = Eigen::VectorXd::Zero(p);
  for (Eigen::Index r = 0; r < n; ++r) {
    const PairedRealization& realization = paired.realizations[static_cast<std::size_t>(r)];
    s.seeds.push_back(realization.seed);
    for (const int m : {realization.gaussian, realization.plus, realization.minus})
      s.inputs.push_back(members[m].first);
    const Measurement& g = members[realization.gaussian].second;
    s.gaussian_samples.row(r) = data_vector(g).transpose();
    s.gaussian_variance += gaussian_variance(g) / static_cast<double>(n);
    // docs/fisher.md: Derivatives: the central difference cancels the seed's cosmic variance to
    // first order and the even (fNL²) response exactly.
    s.derivative_samples.row(r) =
        ((data_vector(members[realization.plus].second) - data_vector(members[realization.minus].second)) /
         (2 * s.fnl))
            .transpose();
  }
  s.derivative = columns_mean_and_error(s.derivative_samples);
  s.gaussian_mean = columns_mean_and_error(s.gaussian_samples);
  return s;
}

}  // namespace bispec
