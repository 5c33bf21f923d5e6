#include "bispec/theory/transfer.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"

namespace bispec {

namespace {

constexpr double kEuler = 2.718281828459045;

// EH98 eqs. 19–20: the pressureless (CDM-like) shape with suppression α and log shift β.
double pressureless_shape(double q, double alpha, double beta) {
  const double log_term = std::log(kEuler + 1.8 * beta * q);
  const double C = 14.2 / alpha + 386.0 / (1.0 + 69.9 * std::pow(q, 1.08));
  return log_term / (log_term + C * q * q);
}

double spherical_bessel_j0(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

}  // namespace

EisensteinHuTransfer::EisensteinHuTransfer(const CosmologyParams& params) : h_(params.h) {
  const double omh2 = params.omega_m * params.h * params.h;
  // EH98 needs f_b > 0 (eq. 15 and the powers of f_b); a vanishing baryon density is taken as a tiny
  // one, as the authors' own code does.
  const double obh2 = std::max(params.omega_b, 1e-5 * params.omega_m) * params.h * params.h;
  f_baryon_ = obh2 / omh2;
  f_cdm_ = 1.0 - f_baryon_;
  const double theta = params.T_cmb / 2.7;
  const double theta4 = theta * theta * theta * theta;

  const double one_plus_z_eq = 2.50e4 * omh2 / theta4;  // EH98 eq. 2 (this is 1 + z_eq)
  k_equality_ = 7.46e-2 * omh2 / (theta * theta);       // EH98 eq. 3
  const double b1 = 0.313 * std::pow(omh2, -0.419) * (1.0 + 0.607 * std::pow(omh2, 0.674));
  const double b2 = 0.238 * std::pow(omh2, 0.223);
  const double z_drag = 1291.0 * std::pow(omh2, 0.251) / (1.0 + 0.659 * std::pow(omh2, 0.828)) *
                        (1.0 + b1 * std::pow(obh2, b2));  // EH98 eq. 4
  // EH98 eq. 5: baryon-to-photon momentum density ratio, R = 31.5 ω_b Θ^-4 (10³/(1+z)).
  const double R_drag = 31.5 * obh2 / theta4 * (1000.0 / (1.0 + z_drag));
  const double R_equality = 31.5 * obh2 / theta4 * (1000.0 / one_plus_z_eq);
  sound_horizon_ = 2.0 / (3.0 * k_equality_) * std::sqrt(6.0 / R_equality) *
                   std::log((std::sqrt(1.0 + R_drag) + std::sqrt(R_drag + R_equality)) /
                            (1.0 + std::sqrt(R_equality)));  // EH98 eq. 6
  k_silk_ =
      1.6 * std::pow(obh2, 0.52) * std::pow(omh2, 0.73) * (1.0 + std::pow(10.4 * omh2, -0.95));  // EH98 eq. 7

  const double a1 = std::pow(46.9 * omh2, 0.670) * (1.0 + std::pow(32.1 * omh2, -0.532));
  const double a2 = std::pow(12.0 * omh2, 0.424) * (1.0 + std::pow(45.0 * omh2, -0.582));
  alpha_c_ = std::pow(a1, -f_baryon_) * std::pow(a2, -f_baryon_ * f_baryon_ * f_baryon_);  // EH98 eq. 11
  const double bc1 = 0.944 / (1.0 + std::pow(458.0 * omh2, -0.708));
  const double bc2 = std::pow(0.395 * omh2, -0.0266);
  beta_c_ = 1.0 / (1.0 + bc1 * (std::pow(f_cdm_, bc2) - 1.0));  // EH98 eq. 12

  const double y = one_plus_z_eq / (1.0 + z_drag);
  const double root = std::sqrt(1.0 + y);
  const double G = y * (-6.0 * root + (2.0 + 3.0 * y) * std::log((root + 1.0) / (root - 1.0)));  // eq. 15
  alpha_b_ = 2.07 * k_equality_ * sound_horizon_ * std::pow(1.0 + R_drag, -0.75) * G;  // EH98 eq. 14
  beta_b_ = 0.5 + f_baryon_ + (3.0 - 2.0 * f_baryon_) * std::sqrt(std::pow(17.2 * omh2, 2) + 1.0);  // eq. 24
  beta_node_ = 8.41 * std::pow(omh2, 0.435);  // EH98 eq. 23
}

double EisensteinHuTransfer::operator()(double k_hmpc) const {
  if (k_hmpc <= 0) return 1.0;
  const double k = k_hmpc * h_;                // EH98 works in 1/Mpc
  const double q = k / (13.41 * k_equality_);  // EH98 eq. 10
  const double ks = k * sound_horizon_;

  const double f = 1.0 / (1.0 + std::pow(ks / 5.4, 4));  // EH98 eq. 18
  const double T_cdm = f * pressureless_shape(q, 1.0, beta_c_) +
                       (1.0 - f) * pressureless_shape(q, alpha_c_, beta_c_);  // EH98 eq. 17

  const double s_tilde = sound_horizon_ / std::cbrt(1.0 + std::pow(beta_node_ / ks, 3));  // EH98 eq. 22
  const double T_baryon =
      (pressureless_shape(q, 1.0, 1.0) / (1.0 + std::pow(ks / 5.2, 2)) +
       alpha_b_ / (1.0 + std::pow(beta_b_ / ks, 3)) * std::exp(-std::pow(k / k_silk_, 1.4))) *
      spherical_bessel_j0(k * s_tilde);          // EH98 eq. 21
  return f_baryon_ * T_baryon + f_cdm_ * T_cdm;  // EH98 eq. 16
}

EisensteinHuNoWiggleTransfer::EisensteinHuNoWiggleTransfer(const CosmologyParams& params) : h_(params.h) {
  omega_m_h2_ = params.omega_m * params.h * params.h;
  const double obh2 = params.omega_b * params.h * params.h;
  const double f_baryon = obh2 / omega_m_h2_;
  const double theta = params.T_cmb / 2.7;
  theta_cmb_sq_ = theta * theta;
  sound_horizon_fit_ =
      44.5 * std::log(9.83 / omega_m_h2_) / std::sqrt(1.0 + 10.0 * std::pow(obh2, 0.75));  // eq. 26
  alpha_gamma_ = 1.0 - 0.328 * std::log(431.0 * omega_m_h2_) * f_baryon +
                 0.38 * std::log(22.3 * omega_m_h2_) * f_baryon * f_baryon;  // EH98 eq. 31
}

double EisensteinHuNoWiggleTransfer::operator()(double k_hmpc) const {
  if (k_hmpc <= 0) return 1.0;
  const double k = k_hmpc * h_;  // 1/Mpc
  // EH98 eqs. 28 and 30: q = k Θ² / (Γ_eff h Mpc^-1), Γ_eff = Ωm h [α_Γ + (1 − α_Γ)/(1 + (0.43 k s)⁴)];
  // with k in 1/Mpc, k/(h Γ_eff) = k / (Ωm h² [...]).
  const double suppression =
      alpha_gamma_ + (1.0 - alpha_gamma_) / (1.0 + std::pow(0.43 * k * sound_horizon_fit_, 4));
  const double q = k * theta_cmb_sq_ / (omega_m_h2_ * suppression);
  const double L0 = std::log(2.0 * kEuler + 1.8 * q);  // EH98 eq. 29
  const double C0 = 14.2 + 731.0 / (1.0 + 62.5 * q);
  return L0 / (L0 + C0 * q * q);
}

namespace {

// Rows of a whitespace table with '#' comments; every row has the first row's column count, which
// must be allowed by `columns_ok` (its message names what is expected). Errors name PATH:LINE.
std::vector<std::vector<double>> read_rows(const std::string& path, const char* what,
                                           bool (*columns_ok)(std::size_t), const char* expected) {
  if (std::filesystem::is_directory(path)) throw Error(path, std::string("is a directory, not a ") + what);
  std::ifstream in(path);
  if (!in) throw Error(path, std::string("cannot read ") + what + ": " + std::strerror(errno));
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::vector<double> row;
    std::string field;
    while (fields >> field) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0' || !std::isfinite(value))
        throw Error(path + ":" + std::to_string(number), "'" + field + "' is not a finite number");
      row.push_back(value);
    }
    if (row.empty()) continue;
    if (rows.empty() && !columns_ok(row.size()))
      throw Error(path + ":" + std::to_string(number),
                  std::string("expected ") + expected + ", got " + std::to_string(row.size()) + " columns");
    if (!rows.empty() && row.size() != rows.front().size())
      throw Error(path + ":" + std::to_string(number), "has " + std::to_string(row.size()) +
                                                           " columns, the first row " +
                                                           std::to_string(rows.front().size()));
    const double k = row[0];
    if (!(k > 0)) throw Error(path + ":" + std::to_string(number), "k must be > 0");
    if (!rows.empty() && !(k > rows.back()[0]))
      throw Error(path + ":" + std::to_string(number), "k must increase from row to row");
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw Error(path, std::string("cannot read ") + what + ": " + std::strerror(errno));
  return rows;
}

// The k and T columns of a transfer file.
void read_transfer_columns(const std::string& path, std::vector<double>& k, std::vector<double>& T) {
  const auto rows = read_rows(
      path, "transfer file", [](std::size_t n) { return n == 2 || n >= 7; },
      "2 columns (k/h T) or the CAMB layout (7 or more, total matter in the 7th)");
  for (const auto& row : rows) {
    k.push_back(row[0]);
    T.push_back(row[row.size() == 2 ? 1 : 6]);
  }
}

}  // namespace

TabulatedTransfer::TabulatedTransfer(const std::string& path) : path_(path) {
  std::vector<double> k, T;
  read_transfer_columns(path, k, T);
  fit(k, T);
}

TabulatedTransfer::TabulatedTransfer(std::string name, const std::vector<double>& k, const std::vector<double>& T)
    : path_(std::move(name)) {
  fit(k, T);
}

void TabulatedTransfer::fit(const std::vector<double>& k, const std::vector<double>& T) {
  const std::string& path = path_;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!(T[i] > 0)) throw Error(path, "T must be > 0 (row " + std::to_string(i + 1) + ")");
    ln_k_.push_back(std::log(k[i]));
    ln_T_.push_back(std::log(T[i]));
  }
  if (ln_k_.size() < 4) throw Error(path, "needs at least 4 rows of k T");
  // T(k → 0) = 1 (docs/conventions.md: Initial conditions) needs a first row on the plateau, far below k_eq ~ 0.01 h/Mpc.
  if (std::exp(ln_k_.front()) > 1e-3)
    throw Error(path, "the first k must be <= 1e-3 h/Mpc, so that T can be normalised to T(k -> 0) = 1");
  const double ln_T0 = ln_T_.front();
  for (double& value : ln_T_) value -= ln_T0;

  // Natural cubic spline through (ln k, ln T): tridiagonal system for the second derivatives.
  const std::size_t n = ln_k_.size();
  second_derivative_.assign(n, 0.0);
  std::vector<double> u(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double sig = (ln_k_[i] - ln_k_[i - 1]) / (ln_k_[i + 1] - ln_k_[i - 1]);
    const double p = sig * second_derivative_[i - 1] + 2.0;
    second_derivative_[i] = (sig - 1.0) / p;
    const double slope_diff = (ln_T_[i + 1] - ln_T_[i]) / (ln_k_[i + 1] - ln_k_[i]) -
                              (ln_T_[i] - ln_T_[i - 1]) / (ln_k_[i] - ln_k_[i - 1]);
    u[i] = (6.0 * slope_diff / (ln_k_[i + 1] - ln_k_[i - 1]) - sig * u[i - 1]) / p;
  }
  second_derivative_[n - 1] = 0.0;
  for (std::size_t i = n - 1; i-- > 0;)
    second_derivative_[i] = second_derivative_[i] * second_derivative_[i + 1] + u[i];
}

double TabulatedTransfer::operator()(double k_hmpc) const {
  if (k_hmpc <= 0) return 1.0;
  const double x = std::log(k_hmpc);
  const std::size_t n = ln_k_.size();
  if (x <= ln_k_.front()) return 1.0;
  if (x >= ln_k_.back()) {
    const double slope = (ln_T_[n - 1] - ln_T_[n - 2]) / (ln_k_[n - 1] - ln_k_[n - 2]);
    return std::exp(ln_T_[n - 1] + slope * (x - ln_k_[n - 1]));
  }
  std::size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (ln_k_[mid] > x ? hi : lo) = mid;
  }
  const double width = ln_k_[hi] - ln_k_[lo];
  const double a = (ln_k_[hi] - x) / width, b = (x - ln_k_[lo]) / width;
  const double y = a * ln_T_[lo] + b * ln_T_[hi] +
                   ((a * a * a - a) * second_derivative_[lo] + (b * b * b - b) * second_derivative_[hi]) *
                       width * width / 6.0;
  return std::exp(y);
}

PowerTableModel read_power_table(const std::string& path, const CosmologyParams& cosmology) {
  const auto rows =
      read_rows(path, "power-spectrum table", [](std::size_t n) { return n == 2; }, "2 columns (k/h P)");
  // P = M² P_φ with M = (2/3) k² T D(0)/(Ωm H0²) and P_φ = 2π² A_φ (k/k0)^{ns−1}/k³ (docs/conventions.md: Initial conditions): the
  // table's T √A_φ = √(P / (M₁² P_φ₁)) for T = 1, A_φ = 1.
  const double growth = Background(cosmology).growth_factor(0.0);
  constexpr double two_pi_sq = 2.0 * 3.141592653589793 * 3.141592653589793;
  std::vector<double> k, scaled_T;
  for (const auto& row : rows) {
    if (!(row[1] > 0)) throw Error(path, "P must be > 0 (at k = " + std::to_string(row[0]) + ")");
    const double m1 = 2.0 / 3.0 * row[0] * row[0] * growth / (cosmology.omega_m * kHubbleOverC * kHubbleOverC);
    const double p_phi1 = two_pi_sq * std::pow(row[0] / cosmology.k0_hmpc(), cosmology.ns - 1.0) /
                          (row[0] * row[0] * row[0]);
    k.push_back(row[0]);
    scaled_T.push_back(std::sqrt(row[1] / (m1 * m1 * p_phi1)));
  }
  PowerTableModel model;
  if (!scaled_T.empty()) model.A_phi = scaled_T.front() * scaled_T.front();
  model.transfer = std::make_unique<TabulatedTransfer>(path, k, scaled_T);  // normalised by its first row
  return model;
}

namespace {
void check_transfer_file(const std::string& name) {
  if (!std::filesystem::exists(name))
    throw Error(name, "is neither a built-in transfer function (eh98, eh98-nowiggle) nor an existing file");
}
}  // namespace

std::unique_ptr<TransferFunction> make_transfer(const std::string& name, const CosmologyParams& params) {
  if (name == "eh98") return std::make_unique<EisensteinHuTransfer>(params);
  if (name == "eh98-nowiggle") return std::make_unique<EisensteinHuNoWiggleTransfer>(params);
  check_transfer_file(name);
  return std::make_unique<TabulatedTransfer>(name);
}

std::unique_ptr<TransferFunction> make_transfer(const std::string& name, const CosmologyParams& params,
                                                MPI_Comm comm) {
  if (name == "eh98" || name == "eh98-nowiggle") return make_transfer(name, params);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<double> k, T;
  collective_try(comm, [&] {
    if (rank != 0) return;
    check_transfer_file(name);
    read_transfer_columns(name, k, T);
  });
  broadcast_from_root(k, comm);
  broadcast_from_root(T, comm);
  return std::make_unique<TabulatedTransfer>(name, k, T);
}

}  // namespace bispec
