// Tree-level theory (docs/conventions.md: Initial conditions, Default cosmology and Theory): growth, EH98 transfer, σ8, the F2 kernel, B0, B112 and
// SC01, against closed forms, fitting formulae and independent numerical solutions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bispec/cli/options.hpp"
#include "bispec/core/error.hpp"
#include "bispec/theory/cosmology.hpp"
#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/transfer.hpp"
#include "bispec/theory/tree_level.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The growth equation D'' + (2 + dlnE/dlna) D' − (3/2) Ωm(a) D = 0 (' = d/dlna), integrated by RK4
// from the matter-dominated solution D = a: an independent check of the integral form.
std::array<double, 2> growth_by_ode(double omega_m, double a_end) {
  const double omega_l = 1.0 - omega_m;
  const auto rhs = [&](double ln_a, const std::array<double, 2>& y) {
    const double a = std::exp(ln_a);
    const double E2 = omega_m / (a * a * a) + omega_l;
    const double dlnE = -1.5 * omega_m / (a * a * a) / E2;
    const double om_a = omega_m / (a * a * a) / E2;
    return std::array<double, 2>{y[1], -(2.0 + dlnE) * y[1] + 1.5 * om_a * y[0]};
  };
  const double a_start = 1e-4;
  std::array<double, 2> y = {a_start, a_start};
  const int steps = 20000;
  const double h = (std::log(a_end) - std::log(a_start)) / steps;
  double x = std::log(a_start);
  for (int i = 0; i < steps; ++i) {
    const auto k1 = rhs(x, y);
    const auto k2 = rhs(x + h / 2, {y[0] + h / 2 * k1[0], y[1] + h / 2 * k1[1]});
    const auto k3 = rhs(x + h / 2, {y[0] + h / 2 * k2[0], y[1] + h / 2 * k2[1]});
    const auto k4 = rhs(x + h, {y[0] + h * k3[0], y[1] + h * k3[1]});
    for (int j = 0; j < 2; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    x += h;
  }
  return {y[0], y[1] / y[0]};  // D, f
}

TEST(Growth, NormalisedInMatterDomination) {
  const Background bg{CosmologyParams{}};
  EXPECT_NEAR(bg.growth_factor(1000.0) * 1001.0, 1.0, 1e-3);
  EXPECT_NEAR(bg.growth_rate(1000.0), 1.0, 1e-3);
  // Einstein–de Sitter: D = a exactly, f = 1.
  CosmologyParams eds;
  eds.omega_m = 1.0;
  eds.omega_b = 0.05;
  const Background eds_bg(eds);
  EXPECT_NEAR(eds_bg.growth_factor(3.0), 0.25, 1e-9);
  EXPECT_NEAR(eds_bg.growth_rate(0.0), 1.0, 1e-9);
}

TEST(Growth, TodayAgreesWithCarrollPressTurnerAndTheOde) {
  const CosmologyParams params;
  const Background bg(params);
  const double om = params.omega_m, ol = params.omega_lambda();
  // Carroll, Press & Turner (1992) eq. 29: g = (5/2) Ωm / [Ωm^{4/7} − ΩΛ + (1 + Ωm/2)(1 + ΩΛ/70)].
  const double cpt = 2.5 * om / (std::pow(om, 4.0 / 7.0) - ol + (1 + om / 2) * (1 + ol / 70));
  EXPECT_NEAR(bg.growth_factor(0.0) / cpt, 1.0, 5e-3);
  const auto [D_ode, f_ode] = growth_by_ode(om, 1.0);
  EXPECT_NEAR(bg.growth_factor(0.0) / D_ode, 1.0, 1e-5);
  EXPECT_NEAR(bg.growth_rate(0.0) / f_ode, 1.0, 1e-5);
  const auto [D1_ode, f1_ode] = growth_by_ode(om, 0.5);
  EXPECT_NEAR(bg.growth_factor(1.0) / D1_ode, 1.0, 1e-5);
  EXPECT_NEAR(bg.growth_rate(1.0) / f1_ode, 1.0, 1e-5);
  // f ≈ Ωm(z)^0.55 (Linder 2005) to better than 1%.
  EXPECT_NEAR(bg.growth_rate(0.0) / std::pow(om, 0.55), 1.0, 1e-2);
}

TEST(Transfer, EisensteinHuLimitsAndWiggles) {
  const CosmologyParams params;
  const EisensteinHuTransfer wiggle(params);
  const EisensteinHuNoWiggleTransfer no_wiggle(params);
  EXPECT_NEAR(wiggle(1e-5), 1.0, 1e-4);
  EXPECT_NEAR(no_wiggle(1e-5), 1.0, 1e-4);
  // EH98 eq. 6 and its fit eq. 26 agree to ~2% (EH98 §4.2).
  const double omh2 = params.omega_m * params.h * params.h, obh2 = params.omega_b * params.h * params.h;
  const double s_fit = 44.5 * std::log(9.83 / omh2) / std::sqrt(1 + 10 * std::pow(obh2, 0.75));
  EXPECT_NEAR(wiggle.sound_horizon_mpc() / s_fit, 1.0, 0.02);
  // The no-wiggle shape follows the full one to a few per cent, and the ratio oscillates around 1 with
  // the acoustic period Δk ≈ 2π/s near k ~ 0.1 h/Mpc.
  int sign_changes = 0;
  double previous = 0, sum = 0;
  int count = 0;
  for (double k = 0.03; k <= 0.3; k += 0.0005) {
    const double ratio = wiggle(k) / no_wiggle(k);
    EXPECT_NEAR(ratio, 1.0, 0.05) << "k = " << k;
    const double deviation = ratio - 1.0;
    if (previous != 0 && deviation * previous < 0) ++sign_changes;
    previous = deviation;
    sum += ratio;
    ++count;
  }
  const double period_hmpc = 2 * kPi / (wiggle.sound_horizon_mpc() * params.h);
  const int expected_changes = static_cast<int>(2 * (0.3 - 0.03) / period_hmpc);
  EXPECT_GE(sign_changes, expected_changes - 2);
  EXPECT_LE(sign_changes, expected_changes + 2);
  EXPECT_NEAR(sum / count, 1.0, 0.01);
  for (double k = 1e-3; k < 10; k *= 1.3) EXPECT_NEAR(wiggle(k) / no_wiggle(k), 1.0, 0.06) << "k = " << k;
}

std::string temporary_path(const std::string& stem) {
  return ::testing::TempDir() + "/" + stem + "_" + std::to_string(static_cast<long>(::getpid())) + ".dat";
}

TEST(Transfer, TableIsNormalisedAndInterpolated) {
  const CosmologyParams params;
  const EisensteinHuNoWiggleTransfer reference(params);
  const std::string two = temporary_path("transfer2"), camb = temporary_path("transfer_camb");
  {
    std::ofstream out2(two), out7(camb);
    out2 << "# k/h T\n";
    for (double lnk = std::log(1e-4); lnk < std::log(20.0); lnk += 0.05) {
      const double k = std::exp(lnk);
      out2 << k << " " << reference(k) << "\n";
      // CAMB layout, unnormalised total matter T in column 7.
      out7 << k << " 1 1 1 1 1 " << 3.7e5 * reference(k) << " 1 1\n";
    }
  }
  const TabulatedTransfer table(two), camb_table(camb);
  for (double k = 1.3e-4; k < 15; k *= 1.7) {
    EXPECT_NEAR(table(k) / reference(k), 1.0, 2e-4) << "k = " << k;
    EXPECT_NEAR(camb_table(k) / reference(k), 1.0, 2e-4) << "k = " << k;
  }
  EXPECT_DOUBLE_EQ(table(1e-6), 1.0);
  EXPECT_NEAR(table(40.0) / reference(40.0), 1.0, 0.02);  // power-law extrapolation
  EXPECT_EQ(make_transfer("eh98", params)->name(), "eh98");
  EXPECT_THROW(make_transfer("eh99", params), Error);
  {
    std::ofstream bad(two);
    bad << "0.01 1\n0.02 0.9\n0.03 0.8\n0.04 0.7\n";  // starts above the plateau
  }
  EXPECT_THROW(TabulatedTransfer{two}, Error);
  std::remove(two.c_str());
  std::remove(camb.c_str());
}

// A P(k) table made from the default model gives back its T and A_φ (docs/conventions.md: Initial conditions: P = M² P_φ), and so
// its σ8; a table that is not positive, or does not start on the plateau, is refused.
TEST(Transfer, PowerTableGivesBackTheModelItWasMadeFrom) {
  const CosmologyParams params;
  const LinearPower model(params);
  const std::string path = temporary_path("power_table");
  {
    std::ofstream out(path);
    out << "# k/h P(k, z = 0)\n";
    for (double lnk = std::log(1e-4); lnk < std::log(20.0); lnk += 0.05) {
      const double k = std::exp(lnk);
      out.precision(12);
      out << k << " " << model.linear(k, 0.0) << "\n";
    }
  }
  PowerTableModel table = read_power_table(path, params);
  // Normalised at the first row, k = 1e-4 h/Mpc, where EH98's T is 0.99989: A_φ and T are off by that
  // much, their product (and so P and σ8) is not.
  EXPECT_NEAR(table.A_phi / params.A_phi, 1.0, 5e-4);
  for (double k = 1.3e-4; k < 15; k *= 1.7) EXPECT_NEAR((*table.transfer)(k) / model.transfer()(k), 1.0, 3e-4);
  CosmologyParams from_table = params;
  from_table.A_phi = table.A_phi;
  const LinearPower rebuilt(from_table, std::move(table.transfer),
                            std::make_shared<EisensteinHuNoWiggleTransfer>(params));
  EXPECT_NEAR(rebuilt.sigma8(0.0) / model.sigma8(0.0), 1.0, 2e-5);
  EXPECT_NEAR(rebuilt.linear(0.1, 1.0) / model.linear(0.1, 1.0), 1.0, 3e-4);
  {
    std::ofstream bad(path);
    bad << "1e-4 100\n2e-4 0\n3e-4 100\n4e-4 100\n";
  }
  EXPECT_THROW(read_power_table(path, params), Error);
  {
    std::ofstream bad(path);
    bad << "1e-4 100 3\n";
  }
  EXPECT_THROW(read_power_table(path, params), Error);
  std::remove(path.c_str());
}

TEST(LinearPower, PrimordialAndPoissonFactors) {
  const CosmologyParams params;
  const LinearPower power(params);
  // docs/conventions.md: Initial conditions written out by hand at k = 1e-4 h/Mpc, where T = 1 to 1e-4.
  const double k = 1e-4, z = 0.5;
  const double H0 = 1.0 / 2997.92458;
  const double D = power.background().growth_factor(z);
  const double P_phi = 2 * kPi * kPi * 7.96e-10 * std::pow(k / (0.02 / 0.7), 0.96 - 1.0) / (k * k * k);
  const double M = 2.0 / 3.0 * k * k * D / (0.279 * H0 * H0);
  EXPECT_NEAR(power.primordial_power(k) / P_phi, 1.0, 1e-12);
  EXPECT_NEAR(power.linear(k, z) / (M * M * P_phi), 1.0, 1e-3);
  EXPECT_NEAR(power.no_wiggle_slope(1e-4), params.ns, 1e-2);  // n → ns on large scales
}

TEST(LinearPower, Sigma8OfTheDefaultCosmology) {
  const LinearPower power{CosmologyParams{}};
  EXPECT_NEAR(power.sigma8(0.0), 0.81, 0.005);
  const Background& bg = power.background();
  EXPECT_NEAR(power.sigma8(1.0) / power.sigma8(0.0), bg.growth_factor(1.0) / bg.growth_factor(0.0), 1e-9);
  // Normalising to σ8 instead of A_φ.
  CosmologyParams normalised;
  normalised.sigma8 = 0.9;
  const LinearPower power9(normalised);
  EXPECT_NEAR(power9.sigma8(0.0), 0.9, 1e-9);
  EXPECT_NEAR(power9.params().A_phi / 7.96e-10, std::pow(0.9 / power.sigma8(0.0), 2), 1e-9);
}

TEST(LinearPower, NonlinearScale) {
  const LinearPower power{CosmologyParams{}};
  for (const double z : {0.0, 1.0, 2.0}) {
    const double k_nl = power.nonlinear_scale(z);
    EXPECT_NEAR(k_nl * k_nl * k_nl * power.no_wiggle(k_nl, z) / (2 * kPi * kPi), 1.0, 1e-8) << "z = " << z;
  }
  EXPECT_GT(power.nonlinear_scale(0.0), 0.1);
  EXPECT_LT(power.nonlinear_scale(0.0), 0.5);
  EXPECT_GT(power.nonlinear_scale(2.0), power.nonlinear_scale(0.0));
}

TEST(TreeLevel, KernelF2ClosedForms) {
  EXPECT_NEAR(kernel_f2(0.1, 0.1, -1.0), 0.0, 1e-15);  // F2(k, −k) = 0
  EXPECT_NEAR(kernel_f2(0.1, 0.1, 1.0), 2.0, 1e-15);   // F2(k, k) = 5/7 + 1 + 2/7
  EXPECT_NEAR(kernel_f2(0.1, 0.3, 0.0), 5.0 / 7.0, 1e-15);
  // Against the vector form F2 = (5/7) α_s + (2/7) β with α_s = (1/2)[k12·k1/k1² + k12·k2/k2²],
  // β = |k12|² (k1·k2) / (2 k1² k2²) (Bernardeau et al. 2002 eq. 45 with 43–44).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const std::array<double, 3> a = {u(rng), u(rng), u(rng)}, b = {u(rng), u(rng), u(rng)};
    const auto dot = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
      return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    };
    const std::array<double, 3> s = {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
    const double aa = dot(a, a), bb = dot(b, b), ab = dot(a, b);
    const double alpha_s = 0.5 * (dot(s, a) / aa + dot(s, b) / bb);
    const double beta = dot(s, s) * ab / (2 * aa * bb);
    const double expected = 5.0 / 7.0 * alpha_s + 2.0 / 7.0 * beta;
    EXPECT_NEAR(kernel_f2(std::sqrt(aa), std::sqrt(bb), ab / std::sqrt(aa * bb)), expected, 1e-12);
  }
}

TEST(TreeLevel, TriangleAngle) {
  EXPECT_NEAR(cos_theta12({0.1, 0.1, 0.1}), -0.5, 1e-15);   // equilateral: θ12 = 2π/3
  EXPECT_NEAR(cos_theta12({0.1, 0.1, 0.2}), 1.0, 1e-15);    // collinear, k3 = k1 + k2
  EXPECT_NEAR(cos_theta12({0.1, 0.1, 1e-9}), -1.0, 1e-12);  // squeezed: θ → π
  EXPECT_THROW(cos_theta12({0.1, 0.1, 0.3}), Error);        // does not close
  EXPECT_THROW(cos_theta12({0.1, -0.1, 0.1}), Error);
}

TEST(TreeLevel, EquilateralReducedBispectrumIsFourSevenths) {
  const LinearPower power{CosmologyParams{}};
  const TreeLevelModel model(power, 0.0, 0.0);
  for (const double k : {0.01, 0.05, 0.2}) {
    const double P = power.linear(k, 0.0);
    EXPECT_NEAR(model.gravitational({k, k, k}) / (3 * P * P), 4.0 / 7.0, 1e-12);
  }
}

TEST(TreeLevel, PrimordialBispectrumScalesWithFnl) {
  const LinearPower power{CosmologyParams{}};
  const TriangleSides t = {0.02, 0.05, 0.06};
  const TreeLevelModel m100(power, 1.0, 100.0), m50(power, 1.0, 50.0), m_neg(power, 1.0, -100.0),
      m0(power, 1.0, 0.0);
  EXPECT_GT(m100.primordial(t), 0.0);
  EXPECT_NEAR(m100.primordial(t) / m50.primordial(t), 2.0, 1e-12);
  EXPECT_NEAR(m_neg.primordial(t) / m100.primordial(t), -1.0, 1e-12);
  EXPECT_EQ(m0.primordial(t), 0.0);
  EXPECT_EQ(m100.gravitational(t), m0.gravitational(t));
  // With P_φ = P/M²: B0 = 2 fNL [M3 P1 P2/(M1 M2) + 2 perm.] (paper eq. 8).
  const double z = 1.0;
  const double M1 = power.poisson_factor(t.k1, z), M2 = power.poisson_factor(t.k2, z),
               M3 = power.poisson_factor(t.k3, z);
  const double P1 = power.linear(t.k1, z), P2 = power.linear(t.k2, z), P3 = power.linear(t.k3, z);
  const double expected =
      200.0 * (M3 * P1 * P2 / (M1 * M2) + M2 * P1 * P3 / (M1 * M3) + M1 * P2 * P3 / (M2 * M3));
  EXPECT_NEAR(m100.primordial(t) / expected, 1.0, 1e-10);
  const TreeLevelBispectrum b = m100.evaluate(t);
  EXPECT_DOUBLE_EQ(b.B_tree, b.B0 + b.B112);
}

// The separable form of every template (the terms a bin average sums) is its closed form, term by term.
TEST(TreeLevel, SeparableTermsSumToTheTemplate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> log_p(-2.0, 3.0);
  for (const PrimordialTemplate shape :
       {PrimordialTemplate::local, PrimordialTemplate::equilateral, PrimordialTemplate::orthogonal}) {
    const std::vector<SeparableTerm> terms = separable_terms(shape);
    EXPECT_EQ(terms.size(), shape == PrimordialTemplate::local ? 3u : 10u);
    for (int trial = 0; trial < 20; ++trial) {
      const double P[3] = {std::pow(10.0, log_p(rng)), std::pow(10.0, log_p(rng)),
                           std::pow(10.0, log_p(rng))};
      double sum = 0;
      for (const SeparableTerm& t : terms) {
        double product = t.coefficient;
        for (int a = 0; a < 3; ++a) product *= std::pow(P[a], t.thirds[static_cast<std::size_t>(a)] / 3.0);
        sum += product;
      }
      const double closed = curvature_bispectrum(shape, 1.0, P[0], P[1], P[2]);
      EXPECT_NEAR(sum, closed,
                  1e-12 * (std::abs(P[0] * P[1]) + std::abs(P[1] * P[2]) + std::abs(P[0] * P[2])))
          << to_string(shape);
    }
  }
}

// 2 F2 P1 P2 in the sides alone (the terms a bin average of B112 sums) is F2 of the angle.
TEST(TreeLevel, GravitationalTermsAreF2OfTheSides) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> side(0.01, 0.3), cosine(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double k1 = side(rng), k2 = side(rng), mu = cosine(rng);
    const double k3 = std::sqrt(k1 * k1 + k2 * k2 + 2 * k1 * k2 * mu);  // |k1 + k2|, k1·k2 = k1 k2 mu
    const double k[3] = {k1, k2, k3};
    double sum = 0;
    for (const GravitationalTerm& t : gravitational_terms()) {
      double product = t.coefficient;
      for (int a = 0; a < 3; ++a) product *= std::pow(k[a], 2 * t.half_powers[static_cast<std::size_t>(a)]);
      sum += product;
    }
    EXPECT_NEAR(sum, 2 * kernel_f2(k1, k2, mu), 1e-12 * (1 + k1 / k2 + k2 / k1));
  }
}

TEST(TreeLevel, SymmetricUnderPermutations) {
  const LinearPower power{CosmologyParams{}};
  const TreeLevelModel model(power, 0.5, 100.0);
  const double k[3] = {0.03, 0.07, 0.085};
  const TreeLevelBispectrum ref = model.evaluate({k[0], k[1], k[2]});
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& o : orders) {
    const TreeLevelBispectrum b = model.evaluate({k[o[0]], k[o[1]], k[o[2]]});
    EXPECT_NEAR(b.B112 / ref.B112, 1.0, 1e-12);
    EXPECT_NEAR(b.B0 / ref.B0, 1.0, 1e-12);
    EXPECT_NEAR(b.B_sc01 / ref.B_sc01, 1.0, 1e-12);
  }
}

TEST(TreeLevel, Sc01ReducesToTreeLevelOnLargeScalesAndHighRedshift) {
  // q → 0: a, b, c → 1.
  for (const double n : {-2.0, -1.5, 0.0, 0.9}) {
    const Sc01Coefficients c = sc01_coefficients(n, 1e-8, 0.8);
    EXPECT_NEAR(c.a, 1.0, 1e-6);
    EXPECT_NEAR(c.b, 1.0, 1e-6);
    EXPECT_NEAR(c.c, 1.0, 1e-6);
    // q → ∞: the hyperextended-PT limit, F2_eff → (5/7) a² with a² = σ8^{−0.4} 0.7 Q3(n) (SC01 §3).
    const Sc01Coefficients hept = sc01_coefficients(n, 1e8, 0.8);
    const double Q3 = (4 - std::pow(2.0, n)) / (1 + std::pow(2.0, n + 1));
    EXPECT_NEAR(hept.a, std::pow(0.8, -0.2) * std::sqrt(0.7 * Q3), 1e-4);
    EXPECT_LT(hept.b, 1e-3);
    EXPECT_LT(hept.c, 1e-3);
  }
  // One point worked by hand, n = −1.5, q = 1, σ8(z) = 0.8: Q3 = (4 − 2^−1.5)/(1 + 2^−0.5) = 2.1360390,
  // b = (1 + 0.4 · 1.5)/2 = 0.8, c = (1 + 4.5/6.5625 · 2^1.5)/(1 + 2²) = 0.58789858.
  const Sc01Coefficients mid = sc01_coefficients(-1.5, 1.0, 0.8);
  EXPECT_NEAR(mid.a, (1 + std::pow(0.8, -0.2) * std::sqrt(0.7 * 2.1360390) * 0.0625) / 1.0625, 1e-7);
  EXPECT_NEAR(mid.b, 0.8, 1e-12);
  EXPECT_NEAR(mid.c, 0.58789858, 1e-7);
  const LinearPower power{CosmologyParams{}};
  const TreeLevelModel low_k(power, 0.0, 0.0);
  const TriangleSides large_scale = {0.002, 0.003, 0.004};
  EXPECT_NEAR(low_k.sc01(large_scale) / low_k.gravitational(large_scale), 1.0, 1e-3);
  const TreeLevelModel high_z(power, 100.0, 0.0);
  const TriangleSides mildly_nonlinear = {0.1, 0.1, 0.15};
  EXPECT_NEAR(high_z.sc01(mildly_nonlinear) / high_z.gravitational(mildly_nonlinear), 1.0, 1e-3);
  // At z = 0 and k ~ 0.2 h/Mpc the fit departs from tree level (it must do something).
  const TriangleSides nonlinear = {0.2, 0.2, 0.2};
  EXPECT_GT(std::abs(low_k.sc01(nonlinear) / low_k.gravitational(nonlinear) - 1.0), 0.05);
}

Error theory_parse_error(const std::vector<std::string>& args) {
  try {
    parse_theory_args(args).validate();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error("");
}

TEST(TheoryOptions, ActionsFlagsAndConfig) {
  const TheoryParams p =
      parse_theory_args({"power", "--z", "1", "--kmin", "0.001", "--kmax=1", "--nk", "8", "--h", "0.68",
                         "--sigma8", "0.8", "--fnl", "+100", "--output", "p.txt"});
  EXPECT_EQ(p.action, TheoryAction::power);
  EXPECT_EQ(*p.z, 1.0);
  EXPECT_EQ(*p.kmin, 0.001);
  EXPECT_EQ(*p.nk, 8);
  EXPECT_EQ(p.cosmology.h, 0.68);
  EXPECT_EQ(*p.cosmology.sigma8, 0.8);
  EXPECT_EQ(*p.fnl, 100.0);
  EXPECT_EQ(p.transfer, "eh98");
  EXPECT_EQ(p.primordial, PrimordialTemplate::local);
  EXPECT_FALSE(p.one_loop);
  EXPECT_NO_THROW(p.validate());

  const std::string ini = temporary_path("theory_ini");
  {
    std::ofstream out(ini);
    out << "[theory]\nz = 2\nomega-m = 0.3\n";
  }
  const TheoryParams q = parse_theory_args({"summary", "--config", ini, "--z", "0.5"});
  EXPECT_EQ(*q.z, 0.5);  // the flag overrides the file
  EXPECT_EQ(q.cosmology.omega_m, 0.3);
  std::remove(ini.c_str());

  EXPECT_EQ(theory_parse_error({"summary", "--z", "0", "--kmin", "1"}).where(), "--kmin");  // power only
  EXPECT_EQ(theory_parse_error({"summary", "--z", "0", "--output", "x.txt"}).where(), "--output");
  EXPECT_EQ(theory_parse_error({"spectrum"}).where(), "spectrum");
  EXPECT_EQ(theory_parse_error({}).where(), "theory");
  EXPECT_EQ(theory_parse_error({"summary"}).where(), "--z");
  EXPECT_EQ(theory_parse_error({"summary", "--z", "0", "--omega-b", "0.5"}).where(), "--omega-b");
  EXPECT_EQ(theory_parse_error(
                {"power", "--z", "0", "--kmin", "1", "--kmax", "0.5", "--nk", "4", "--output", "p.txt"})
                .where(),
            "--kmax");
  // The one-loop bispectrum of a triangle table needs the infrared cutoff of B112^II (no box to take
  // it from) when fNL is not 0; at fNL = 0 that term vanishes and no cutoff is asked for.
  const Error one_loop = theory_parse_error(
      {"bispectrum", "--triangles", "t.txt", "--z", "0", "--fnl", "100", "--one-loop", "--output", "b.txt"});
  EXPECT_EQ(one_loop.where(), "--kir");
  EXPECT_TRUE(
      parse_theory_args({"bispectrum", "--triangles", "t.txt", "--z", "0", "--one-loop", "--output", "b.txt"})
          .one_loop);
  EXPECT_TRUE(parse_theory_args({"bispectrum", "--triangles", "t.txt", "--z", "0", "--fnl", "0", "--one-loop",
                                 "--output", "b.txt"})
                  .one_loop);
  EXPECT_EQ(theory_parse_error({"bispectrum", "--z", "0", "--output", "b.txt"}).where(), "--triangles");
  const TheoryParams loop =
      parse_theory_args({"power", "--z", "0", "--kmin", "0.01", "--kmax", "0.3", "--nk", "4", "--one-loop",
                         "--loop-resolution", "2", "--output", "p.txt"});
  EXPECT_TRUE(loop.one_loop);
  EXPECT_EQ(loop.loop_resolution, 2);
  EXPECT_FALSE(loop.fnl.has_value());  // the default is decided by run_theory (0, or the --from file's)
  EXPECT_NO_THROW(loop.validate());
  EXPECT_EQ(theory_parse_error({"power", "--z", "0", "--kmin", "1e-6", "--kmax", "0.3", "--nk", "4",
                                "--one-loop", "--output", "p.txt"})
                .where(),
            "--kmin");
  EXPECT_EQ(theory_parse_error({"power", "--z", "0", "--kmin", "0.01", "--kmax", "0.3", "--nk", "4",
                                "--loop-resolution", "0", "--output", "p.txt"})
                .where(),
            "--loop-resolution");
  EXPECT_EQ(theory_parse_error({"bispectrum", "--triangles", "t.txt", "--z", "0", "--template", "folded",
                                "--output", "b.txt"})
                .where(),
            "--template");
  EXPECT_EQ(parse_theory_args({"bispectrum", "--triangles", "t.txt", "--z", "0", "--template", "equilateral",
                               "--output", "b.txt"})
                .primordial,
            PrimordialTemplate::equilateral);
  // HDF5 output is accepted (docs/conventions.md: Theory T.h5); --kir belongs to the one-loop bispectrum only.
  EXPECT_NO_THROW(
      parse_theory_args({"bispectrum", "--triangles", "t.txt", "--z", "0", "--output", "b.h5"}).validate());
  EXPECT_TRUE(parse_theory_args({"bispectrum", "--triangles", "t.txt", "--z", "0", "--output", "b.h5"})
                  .hdf5_output());
  EXPECT_EQ(theory_parse_error({"bispectrum", "--triangles", "t.txt", "--z", "0", "--kir", "0.004",
                                "--output", "b.txt"})
                .where(),
            "--kir");
}

}  // namespace
}  // namespace bispec
