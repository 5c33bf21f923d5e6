// `bispec fisher` (docs/fisher.md) on synthetic suites written here in the layout of `bispec measure`:
// fNL = 0 data vectors built so that their sample covariance is exactly a chosen matrix C, and ±f
// partners whose per-seed derivatives scatter around a chosen d with mean exactly d. σ(fNL) is then
// known in closed form: (Σ d_i²/σ_i²)^{-1/2} for the Gaussian covariance, (h dᵀC⁻¹d)^{-1/2} with the
// Hartlap factor h for the sample one, and a shrinkage weight recomputed by plain loops. Run at 1,
// 2 and 3 ranks (rank 0 does the work; the others must share its outcome and its errors).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bispec/combine/suite_pairing.hpp"
#include "bispec/core/error.hpp"
#include "bispec/fisher/covariance.hpp"
#include "bispec/fisher/forecast.hpp"
#include "bispec/fisher/run_fisher.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr int kPower = 3, kTriangles = 4, kPoints = kPower + kTriangles;
constexpr double kFnl = 50, kShot = 100;

// The members of a synthetic suite, before they are written.
struct Synthetic {
  Eigen::MatrixXd covariance;  // C: the exact sample covariance of the fNL = 0 data vectors
  Eigen::VectorXd derivative;  // d: the mean over seeds of [X(+f) − X(−f)]/2f
  std::vector<Measurement> gaussian, plus, minus;
  // The Gaussian prediction of each point, averaged over the fNL = 0 members, computed here from
  // the definitions (docs/conventions.md: Estimators), not by the code under test.
  Eigen::VectorXd gaussian_variance;
};

Measurement layout(long long seed, double fnl) {
  Measurement m;
  m.box_size = 100;
  m.ngrid = 16;
  m.n_particles = 4096;
  m.mas = "cic";
  m.dk = 3;
  const double kf = 2 * kPi / 100, width = 3 * kf;
  m.kmin = width / 2;
  m.kmax = m.kmin + 3 * width;
  m.shot_noise = kShot;
  m.shot_noise_mode = "poisson";
  m.redshift = 1;
  m.input = "synthetic";
  m.version = "test";
  m.fnl = fnl;
  m.seed = seed;
  PowerSpectrumTable& p = m.power();
  for (int b = 0; b < kPower; ++b) {
    p.k_lo.push_back(m.kmin + b * width);
    p.k_hi.push_back(m.kmin + (b + 1) * width);
    p.k_center.push_back((b + 1) * width);
    p.k_eff.push_back((b + 1.02) * width);
  }
  p.n_modes = {18, 90, 250};
  BispectrumTable& t = m.bispectrum();
  // Largest sides in bins 0, 1, 1, 2: the kmax scan takes 1, 3 and 4 triangles.
  t.i1 = {0, 0, 1, 1};
  t.i2 = {0, 1, 1, 2};
  t.i3 = {0, 1, 1, 2};
  for (std::size_t r = 0; r < 4; ++r) {
    t.k1.push_back((t.i1[r] + 1) * width);
    t.k2.push_back((t.i2[r] + 1) * width);
    t.k3.push_back((t.i3[r] + 1) * width);
    t.k1_eff.push_back(t.k1.back() * 1.01);
    t.k2_eff.push_back(t.k2.back() * 1.01);
    t.k3_eff.push_back(t.k3.back() * 1.01);
    t.cos12_eff.push_back(-0.5);
    t.ntri.push_back(100 * (static_cast<std::int64_t>(r) + 1));
  }
  return m;
}

void set_data(Measurement& m, const Eigen::VectorXd& x, const Eigen::VectorXd& var_gauss) {
  m.power().P.assign(x.data(), x.data() + kPower);
  BispectrumTable& t = m.bispectrum();
  t.B.assign(x.data() + kPower, x.data() + kPoints);
  t.var_gauss.assign(var_gauss.data(), var_gauss.data() + kTriangles);
  t.B_shot.assign(kTriangles, 0.0);
  t.Q = t.P_k1 = t.P_k2 = t.P_k3 = t.B_shot;
}

// N realizations (N > p: with the exact sample covariance C): standard normal draws, centred, whitened by the
// Cholesky factor of their own sample covariance, then coloured by that of C.
Synthetic make_suite(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Synthetic s;
  const Eigen::VectorXd sigma = (Eigen::VectorXd(kPoints) << 300, 80, 20, 4e5, 1e5, 8e4, 2e4).finished();
  Eigen::MatrixXd a(kPoints, kPoints);
  for (int i = 0; i < kPoints; ++i)
    for (int j = 0; j < kPoints; ++j) a(i, j) = normal(rng);
  Eigen::MatrixXd correlation = a * a.transpose() + kPoints * Eigen::MatrixXd::Identity(kPoints, kPoints);
  const Eigen::VectorXd scale = correlation.diagonal().cwiseSqrt().cwiseInverse();
  correlation = scale.asDiagonal() * correlation * scale.asDiagonal();
  s.covariance = sigma.asDiagonal() * correlation * sigma.asDiagonal();
  s.derivative = (Eigen::VectorXd(kPoints) << 3, -0.5, 0.2, 4e3, 1.5e3, -600, 300).finished();
  const Eigen::VectorXd mean = (Eigen::VectorXd(kPoints) << 2e4, 8e3, 3e3, 5e7, 1e7, 6e6, 1.5e6).finished();

  Eigen::MatrixXd z(n, kPoints), noise(n, kPoints);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < kPoints; ++i) z(r, i) = normal(rng), noise(r, i) = normal(rng);
  z = z.rowwise() - z.colwise().mean();
  noise = noise.rowwise() - noise.colwise().mean();  // Σ_r η_r = 0: the mean derivative is d exactly
  // Fewer than p + 1 realizations cannot have a full-rank sample covariance: those are left unwhitened.
  const Eigen::MatrixXd own = z.transpose() * z / (n - 1);
  const Eigen::MatrixXd white = n > kPoints ? Eigen::MatrixXd(Eigen::MatrixXd(own.llt().matrixL())
                                                                  .triangularView<Eigen::Lower>()
                                                                  .solve(z.transpose())
                                                                  .transpose())
                                            : z;
  const Eigen::MatrixXd y = white * Eigen::MatrixXd(s.covariance.llt().matrixL()).transpose();

  const Eigen::VectorXd triangle_variance = sigma.tail(kTriangles).array().square();
  s.gaussian_variance = Eigen::VectorXd::Zero(kPoints);
  for (int r = 0; r < n; ++r) {
    const Eigen::VectorXd x = mean + y.row(r).transpose();
    const Eigen::VectorXd eta = 0.3 * kFnl * sigma.cwiseProduct(noise.row(r).transpose()) / 100;
    Measurement g = layout(100 + r, 0), plus = layout(100 + r, kFnl), minus = layout(100 + r, -kFnl);
    const Eigen::VectorXd var_g = triangle_variance * (1 + 0.2 * std::sin(r));
    set_data(g, x, var_g);
    // The ± members carry another var_gauss, which must not enter the Gaussian covariance.
    set_data(plus, x + kFnl * s.derivative + eta, 1e3 * var_g);
    set_data(minus, x - kFnl * s.derivative - eta, 1e3 * var_g);
    for (int b = 0; b < kPower; ++b)
      s.gaussian_variance(b) +=
          2 * (x(b) + kShot) * (x(b) + kShot) / static_cast<double>(g.power().n_modes[b]) / n;
    s.gaussian_variance.tail(kTriangles) += var_g / n;
    s.gaussian.push_back(g), s.plus.push_back(plus), s.minus.push_back(minus);
  }
  return s;
}

// Which points a kmax step uses, by the same rule the docs state: largest bin centre <= kmax.
std::vector<int> used_points(int set, int step) {
  const int power_bins[3] = {1, 2, 3}, triangle_rows[3] = {1, 3, 4};
  std::vector<int> points;
  if (set != 1)
    for (int b = 0; b < power_bins[step]; ++b) points.push_back(b);
  if (set != 0)
    for (int t = 0; t < triangle_rows[step]; ++t) points.push_back(kPower + t);
  return points;
}

double expected_gaussian_sigma(const Synthetic& s, int set, int step) {
  double information = 0;
  for (const int i : used_points(set, step))
    information += s.derivative(i) * s.derivative(i) / s.gaussian_variance(i);
  return 1 / std::sqrt(information);
}

Eigen::MatrixXd block(const Eigen::MatrixXd& m, const std::vector<int>& points) {
  Eigen::MatrixXd out(points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j) out(i, j) = m(points[i], points[j]);
  return out;
}

Eigen::VectorXd part(const Eigen::VectorXd& v, const std::vector<int>& points) {
  Eigen::VectorXd out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out(i) = v(points[i]);
  return out;
}

// (h dᵀ C⁻¹ d)^{-1/2} on the true C through a full-pivoting LU (not the code's Cholesky); NaN where
// N <= p + 2.
double expected_sample_sigma(const Synthetic& s, int n, int set, int step) {
  const std::vector<int> points = used_points(set, step);
  const int p = static_cast<int>(points.size());
  if (n <= p + 2) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd d = part(s.derivative, points);
  const double hartlap = static_cast<double>(n - p - 2) / (n - 1);
  return 1 / std::sqrt(hartlap * d.dot(block(s.covariance, points).fullPivLu().solve(d)));
}

class FisherTest : public testing::SharedTempDirTest {
 protected:
  FisherTest() : SharedTempDirTest("bispec_fisher") {}

  // Rank 0 writes the members (GAUSSIAN g_R.h5, plus p_R.h5, minus m_R.h5); every rank gets the names.
  std::vector<std::string> write(const Synthetic& s) {
    std::vector<std::string> files;
    for (std::size_t r = 0; r < s.gaussian.size(); ++r)
      for (const auto& [tag, members] :
           {std::pair<const char*, const std::vector<Measurement>*>{"g", &s.gaussian},
            {"p", &s.plus},
            {"m", &s.minus}}) {
        files.push_back(path(std::string(tag) + std::to_string(r) + ".h5"));
        if (root()) write_measurement_hdf5((*members)[r], files.back(), true);
      }
    MPI_Barrier(comm_);
    return files;
  }

  std::vector<FisherResult> run(const std::vector<std::string>& inputs, CovarianceKind kind,
                                const std::string& output = "out") {
    FisherParams params;
    params.inputs = inputs;
    params.output = path(output);
    params.covariance = kind;
    params.overwrite = true;
    params.quiet = true;
    return run_fisher(params, comm_);
  }

  // The error every rank gets, and the outputs left: none.
  std::string refusal(const std::vector<std::string>& inputs, CovarianceKind kind) {
    std::string message;
    try {
      run(inputs, kind, "refused");
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      message = e.message();
    }
    MPI_Barrier(comm_);
    EXPECT_FALSE(fs::exists(path("refused.txt")));
    EXPECT_FALSE(fs::exists(path("refused.h5")));
    return message;
  }
};

// The table OUT.txt as numbers (rows of kmax sigma_P sigma_B sigma_PB).
std::vector<std::vector<double>> read_table(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    for (std::string field; fields >> field;) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

TEST_F(FisherTest, GaussianCovarianceGivesTheSumOverPoints) {
  const Synthetic s = make_suite(6, 11);
  const std::vector<std::string> files = write(s);
  const std::vector<FisherResult> results = run(files, CovarianceKind::gaussian);
  if (!root()) {
    EXPECT_TRUE(results.empty());
    return;
  }
  ASSERT_EQ(results.size(), 1u);
  const Forecast& f = results[0].forecast;
  ASSERT_EQ(f.steps.size(), 3u);
  const std::vector<std::vector<double>> table = read_table(path("out.txt"));
  ASSERT_EQ(table.size(), 3u);
  for (int step = 0; step < 3; ++step) {
    ASSERT_EQ(table[step].size(), 4u);
    EXPECT_NEAR(table[step][0], (step + 1) * 6 * kPi / 100, 1e-9);
    for (int set = 0; set < 3; ++set) {
      const double expected = expected_gaussian_sigma(s, set, step);
      EXPECT_NEAR(f.steps[step].sigma[set], expected, 1e-10 * expected) << "set " << set << " step " << step;
      EXPECT_NEAR(table[step][set + 1], expected, 1e-8 * expected);
      EXPECT_DOUBLE_EQ(f.steps[step].condition[set], 1.0);  // a diagonal's correlation matrix is I
    }
  }
  // The derivative is d, with a spread over the seeds.
  for (int i = 0; i < kPoints; ++i) {
    EXPECT_NEAR(results[0].suite.derivative.mean[i], s.derivative(i), 1e-9 * std::abs(s.derivative(i)));
    EXPECT_GT(results[0].suite.derivative.err[i], 0);
  }
  const h5::Id file = h5::open_file(path("out.h5"));
  const std::vector<double> sigma_pb = h5::read_dataset_1d<double>(file.get(), "scan/sigma_PB", "out.h5");
  ASSERT_EQ(sigma_pb.size(), 3u);
  EXPECT_DOUBLE_EQ(sigma_pb[2], f.steps[2].sigma[2]);
  EXPECT_EQ(h5::read_attribute_string(file.get(), "covariance", "", "out.h5"), "gaussian");
}

TEST_F(FisherTest, SampleCovarianceMatchesTheClosedFormWithHartlap) {
  for (const int n : {14, 8}) {  // 8: P+B at the last kmax (7 points) has too few realizations
    const Synthetic s = make_suite(n, 7 + n);
    const std::vector<std::string> files = write(s);
    const std::vector<FisherResult> results = run(files, CovarianceKind::sample);
    if (!root()) continue;
    ASSERT_EQ(results.size(), 1u);
    const Forecast& f = results[0].forecast;
    ASSERT_EQ(f.steps.size(), 3u);
    const std::vector<std::vector<double>> table = read_table(path("out.txt"));
    ASSERT_EQ(table.size(), 3u);
    int nan_rows = 0;
    for (int step = 0; step < 3; ++step)
      for (int set = 0; set < 3; ++set) {
        const double expected = expected_sample_sigma(s, n, set, step);
        if (std::isnan(expected)) {
          EXPECT_TRUE(std::isnan(f.steps[step].sigma[set]))
              << "n " << n << " set " << set << " step " << step;
          EXPECT_TRUE(std::isnan(table[step][set + 1]));
          ++nan_rows;
          continue;
        }
        // Within 1% is the requirement; by construction the match is to round-off.
        EXPECT_NEAR(f.steps[step].sigma[set], expected, 1e-8 * expected)
            << "n " << n << " set " << set << " step " << step;
        EXPECT_NEAR(table[step][set + 1], expected, 1e-8 * expected);
      }
    EXPECT_EQ(nan_rows, n == 8 ? 1 : 0);
    EXPECT_EQ(f.notes.empty(), n != 8);
    // The sample covariance written is C.
    EXPECT_LT((f.sample - s.covariance).norm(), 1e-9 * s.covariance.norm());
  }
}

TEST_F(FisherTest, ShrinkageUsesTheDocumentedWeight) {
  const int n = 6;
  const Synthetic s = make_suite(n, 5);
  const std::vector<std::string> files = write(s);
  const std::vector<FisherResult> results = run(files, CovarianceKind::shrinkage);
  if (!root()) return;
  ASSERT_EQ(results.size(), 1u);
  // Schäfer & Strimmer with the Gaussian target, by plain loops on the standardised data.
  std::vector<std::vector<double>> x(n, std::vector<double>(kPoints));
  for (int r = 0; r < n; ++r) {
    const Measurement& g = s.gaussian[r];
    for (int i = 0; i < kPoints; ++i)
      x[r][i] = (i < kPower ? g.power().P[i] : g.bispectrum().B[i - kPower]) / std::sqrt(s.gaussian_variance(i));
  }
  std::vector<double> mean(kPoints, 0);
  for (int i = 0; i < kPoints; ++i)
    for (int r = 0; r < n; ++r) mean[i] += x[r][i] / n;
  double numerator = 0, denominator = 0;
  for (int i = 0; i < kPoints; ++i)
    for (int j = 0; j < kPoints; ++j) {
      double wbar = 0;
      for (int r = 0; r < n; ++r) wbar += (x[r][i] - mean[i]) * (x[r][j] - mean[j]) / n;
      double spread = 0;
      for (int r = 0; r < n; ++r) {
        const double w = (x[r][i] - mean[i]) * (x[r][j] - mean[j]) - wbar;
        spread += w * w;
      }
      numerator += n * spread / std::pow(n - 1.0, 3);
      const double sij = n * wbar / (n - 1.0);
      denominator += (sij - (i == j)) * (sij - (i == j));
    }
  const double weight = std::min(1.0, std::max(0.0, numerator / denominator));
  const ForecastStep& last = results[0].forecast.steps.back();
  EXPECT_NEAR(last.shrinkage[2], weight, 1e-12);
  EXPECT_GT(weight, 0);
  EXPECT_LT(weight, 1);
  // The shrunk matrix in standardised units, (1 − λ) S + λ I, back to the data's units.
  Eigen::MatrixXd shrunk(kPoints, kPoints);
  for (int i = 0; i < kPoints; ++i)
    for (int j = 0; j < kPoints; ++j) {
      double sij = 0;
      for (int r = 0; r < n; ++r) sij += (x[r][i] - mean[i]) * (x[r][j] - mean[j]) / (n - 1);
      shrunk(i, j) = ((1 - weight) * sij + weight * (i == j)) *
                     std::sqrt(s.gaussian_variance(i) * s.gaussian_variance(j));
    }
  const double expected = 1 / std::sqrt(s.derivative.dot(shrunk.fullPivLu().solve(s.derivative)));
  EXPECT_NEAR(last.sigma[2], expected, 1e-8 * expected);
  // With 6 realizations of 7 points the sample covariance alone is refused (nan), shrinkage is not.
  EXPECT_TRUE(std::isfinite(last.sigma[2]));
}

TEST_F(FisherTest, SuiteFolderWithTwoRedshiftsGivesOneForecastEach) {
  Synthetic s = make_suite(5, 3);
  if (root())
    for (const double z : {0.0, 1.0})
      for (std::size_t r = 0; r < s.gaussian.size(); ++r)
        for (Measurement* m : {&s.gaussian[r], &s.plus[r], &s.minus[r]}) {
          m->redshift = z;
          const std::string folder = path("suite/members/r" + std::to_string(r) + "_fnl" +
                                          std::to_string(static_cast<int>(*m->fnl)));
          fs::create_directories(folder);
          write_measurement_hdf5(*m, folder + "/z" + (z == 0 ? "0" : "1") + ".h5", true);
          // A linear mesh beside it is not a member.
          std::ofstream(folder + "/linear_z0.h5") << "not a measurement";
        }
  MPI_Barrier(comm_);
  const std::vector<FisherResult> results = run({path("suite")}, CovarianceKind::gaussian, "forecast");
  if (!root()) return;
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].suite.redshift, 0.0);
  EXPECT_EQ(results[1].suite.redshift, 1.0);
  EXPECT_EQ(results[0].suite.n_realizations(), 5);
  for (const char* file : {"forecast.z0.txt", "forecast.z0.h5", "forecast.z1.txt", "forecast.z1.h5"})
    EXPECT_TRUE(fs::exists(path(file))) << file;
}

TEST_F(FisherTest, BadSuitesAreRefusedOnEveryRankAndWriteNothing) {
  const Synthetic s = make_suite(6, 2);
  std::vector<std::string> files = write(s);
  // Members of another binning.
  Measurement other = s.gaussian[1];
  other.dk = 2;
  if (root()) write_measurement_hdf5(other, path("other_dk.h5"), true);
  MPI_Barrier(comm_);
  std::vector<std::string> mixed = files;
  mixed[3] = path("other_dk.h5");  // replaces g1
  EXPECT_NE(refusal(mixed, CovarianceKind::gaussian).find("dk 2 differs"), std::string::npos);

  // A seed missing its −f partner.
  std::vector<std::string> no_minus = files;
  no_minus.erase(no_minus.begin() + 5);  // m1
  EXPECT_NE(refusal(no_minus, CovarianceKind::gaussian).find("seed 101 has no member with fnl = -50"),
            std::string::npos);
  // No −f member at all.
  std::vector<std::string> plus_only;
  for (std::size_t i = 0; i < files.size(); ++i)
    if (i % 3 != 2) plus_only.push_back(files[i]);
  EXPECT_NE(refusal(plus_only, CovarianceKind::gaussian).find("no member with fnl = -50: the derivative"),
            std::string::npos);
  // fNL = 0 only.
  std::vector<std::string> gaussian_only;
  for (std::size_t i = 0; i < files.size(); i += 3) gaussian_only.push_back(files[i]);
  EXPECT_NE(refusal(gaussian_only, CovarianceKind::gaussian).find("every member has fnl = 0"),
            std::string::npos);

  // A singular sample covariance: triangle 3 is twice triangle 2 in every fNL = 0 member.
  Synthetic collinear = make_suite(12, 4);
  for (Measurement& g : collinear.gaussian) g.bispectrum().B[3] = 2 * g.bispectrum().B[2];
  const std::vector<std::string> collinear_files = write(collinear);
  const std::string singular = refusal(collinear_files, CovarianceKind::sample);
  EXPECT_NE(singular.find("sample covariance of B at kmax"), std::string::npos) << singular;
  EXPECT_NE(singular.find("is singular"), std::string::npos) << singular;
  // A zero Gaussian variance.
  Synthetic zero = make_suite(6, 4);
  for (Measurement& g : zero.gaussian) g.bispectrum().var_gauss[0] = 0;
  const std::string zero_variance = refusal(write(zero), CovarianceKind::gaussian);
  EXPECT_NE(zero_variance.find("is singular: the variance of data point"), std::string::npos)
      << zero_variance;
}

TEST_F(FisherTest, IllConditionedCovarianceIsAWarningWithItsNumber) {
  Synthetic s = make_suite(14, 9);
  for (Measurement& g : s.gaussian)
    g.bispectrum().B[3] = 2 * g.bispectrum().B[2] * (1 + 1e-6 * std::sin(g.bispectrum().B[0]));
  std::vector<SuiteMemberFile> members;
  for (std::size_t r = 0; r < s.gaussian.size(); ++r) {
    members.emplace_back("g" + std::to_string(r), s.gaussian[r]);
    members.emplace_back("p" + std::to_string(r), s.plus[r]);
    members.emplace_back("m" + std::to_string(r), s.minus[r]);
  }
  const Forecast f = forecast(fisher_suite(members), CovarianceKind::sample, 0);
  ASSERT_FALSE(f.warnings.empty());
  EXPECT_NE(f.warnings.front().find("ill-conditioned"), std::string::npos) << f.warnings.front();
  EXPECT_NE(f.warnings.front().find("condition number up to"), std::string::npos);
  EXPECT_GT(f.steps.back().condition[1], 1e6);
}

}  // namespace
}  // namespace bispec
