// One-loop bispectrum (paper §2.2, eq. 16 and eqs. 18–26; docs/conventions.md: Theory) and the kernels:
// F_n (n ≤ 4) against an independent unsymmetrised recursion symmetrised by permutations, F2/F3 closed
// forms and limits; each of the nine terms against an independent crude quadrature (midpoint rule in
// spherical coordinates about the nearest singular point, Voronoi cells) on equilateral, squeezed,
// isosceles and generic triangles at z = 0 and 1; integral against factorised forms; convergence in
// resolution; scaling with D(z) and fNL; symmetry under permutations of the sides.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/theory/kernels.hpp"
#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/one_loop_bispectrum.hpp"
#include "bispec/theory/one_loop_power.hpp"
#include "spt_recursion.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKir = 2 * kPi / 1600;  // k_f of the paper's box (docs/conventions.md: Default cosmology)

// ---------------------------------------------------------------------------------------------
// Kernels

using testing::spt_recursion;

KernelPair by_permutations(std::vector<Vec3> q) {
  std::vector<int> order(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) order[i] = static_cast<int>(i);
  KernelPair sum;
  int count = 0;
  do {
    std::vector<Vec3> p;
    for (int i : order) p.push_back(q[static_cast<std::size_t>(i)]);
    const KernelPair k = spt_recursion(p);
    sum.F += k.F;
    sum.G += k.G;
    ++count;
  } while (std::next_permutation(order.begin(), order.end()));
  return {sum.F / count, sum.G / count};
}

Vec3 random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

TEST(Kernels, SymmetrisedRecursionMatchesPermutations) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec3> q;
    for (std::size_t n = 1; n <= 4; ++n) {
      q.push_back(random_vector(rng));
      const KernelPair a = symmetric_kernels(q.data(), n), b = by_permutations(q);
      EXPECT_NEAR(a.F, b.F, 1e-12 * (1 + std::abs(b.F))) << "n = " << n;
      EXPECT_NEAR(a.G, b.G, 1e-12 * (1 + std::abs(b.G))) << "n = " << n;
    }
  }
}

TEST(Kernels, ClosedFormsAndLimits) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 a = random_vector(rng), b = random_vector(rng), c = random_vector(rng);
    const double na = std::sqrt(dot(a, a)), nb = std::sqrt(dot(b, b)), mu = dot(a, b) / (na * nb);
    // F2 = 5/7 + (μ/2)(a/b + b/a) + (2/7) μ², G2 = 3/7 + (μ/2)(a/b + b/a) + (4/7) μ².
    const Vec3 ab[2] = {a, b};
    EXPECT_NEAR(kernel_f2(a, b), 5.0 / 7 + 0.5 * mu * (na / nb + nb / na) + 2.0 / 7 * mu * mu, 1e-12);
    EXPECT_NEAR(symmetric_kernels(ab, 2).F, kernel_f2(a, b), 1e-12);
    EXPECT_NEAR(symmetric_kernels(ab, 2).G, 3.0 / 7 + 0.5 * mu * (na / nb + nb / na) + 4.0 / 7 * mu * mu,
                1e-12);
    // F_n → 0 as the total momentum → 0 (as k²): scale the last vector to close the sum up to ε.
    for (const double eps : {1e-3, 1e-4}) {
      const Vec3 e = {eps, 0, 0};
      const double f2 = kernel_f2(a, -a + e), f3 = kernel_f3(a, b, -(a + b) + e),
                   f4 = kernel_f4(a, b, c, -(a + b + c) + e);
      EXPECT_LT(std::abs(f2), 50 * eps * eps / dot(a, a));
      EXPECT_LT(std::abs(f3), 1e4 * eps * eps);
      EXPECT_LT(std::abs(f4), 1e6 * eps * eps);
    }
  }
  // Squeezed limit of F2: F2(k, q) → (k·q)/(2q²) as q → 0 (the 1/q dipole).
  const Vec3 k = {0, 0, 0.1}, q = {0, 1e-6, 1e-6};
  EXPECT_NEAR(kernel_f2(k, q) * dot(q, q) / (0.5 * dot(k, q)), 1.0, 1e-4);
  // F3(k, q, −q) against the closed-form angular integral f(r) of P13 (one_loop_power.hpp).
  for (const double r : {0.1, 0.5, 2.0, 7.0}) {
    double integral = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double mu = -1 + (i + 0.5) * 2.0 / n;
      const Vec3 qq = {r * std::sqrt(1 - mu * mu), 0, r * mu};
      integral += kernel_f3({0, 0, 1}, qq, -qq) * 2.0 / n;
    }
    EXPECT_NEAR(1512 * r * r * integral, p13_kernel(r), 2e-5 * std::abs(p13_kernel(r)) + 1e-4) << r;
  }
  // Collapsed limit of F4 in B114: F4(q, −q, k1, k2) → finite × k²/q² as q → ∞ (q² F4 bounded).
  const Vec3 k1 = {0, 0, 0.1}, k2 = {0.05, 0, -0.02};
  const double big1 = kernel_f4({0, 1e3, 0}, {0, -1e3, 0}, k1, k2) * 1e6,
               big2 = kernel_f4({0, 2e3, 0}, {0, -2e3, 0}, k1, k2) * 4e6;
  EXPECT_NEAR(big1, big2, 1e-3 * std::abs(big2) + 1e-9);
}

// ---------------------------------------------------------------------------------------------
// An independent crude quadrature of the nine terms: written from the paper's equations, integrated
// by the midpoint rule in (ln x, cos θ, φ) about each of the seven points where an internal momentum
// vanishes, each node kept only in the Voronoi cell of its centre (so the cells tile space; the model
// uses a smooth partition and Gauss–Legendre), with the radial grid split at k_ir.
OneLoopBispectrumTerms crude_terms(const LinearPower& power, double z, double fnl, const TriangleSides& t,
                                   double k_ir, int nr, int nmu, int nphi) {
  const TabulatedLinearPower table(power, z, 1e-6, 100.0);
  const double mu12 = (t.k3 * t.k3 - t.k1 * t.k1 - t.k2 * t.k2) / (2 * t.k1 * t.k2);
  const Vec3 K[3] = {{0, 0, t.k1},
                     {t.k2 * std::sqrt(1 - mu12 * mu12), 0, t.k2 * mu12},
                     {-t.k2 * std::sqrt(1 - mu12 * mu12), 0, -t.k1 - t.k2 * mu12}};
  const auto M = [&](double k) { return table.at(k).M; };
  const auto Pphi = [&](double k) { return table.at(k).P_phi; };
  const auto P = [&](double k) { return table.at(k).P; };
  const auto mag = [](const Vec3& v) { return std::sqrt(dot(v, v)); };
  const auto B0 = [&](double a, double b, double c) {  // paper eqs. 8, 2
    return M(a) * M(b) * M(c) * 2 * fnl * (Pphi(a) * Pphi(b) + Pphi(a) * Pphi(c) + Pphi(b) * Pphi(c));
  };
  double Pe[3], Me[3], Phe[3];
  for (int a = 0; a < 3; ++a) {
    Pe[a] = P(mag(K[a]));
    Me[a] = M(mag(K[a]));
    Phe[a] = Pphi(mag(K[a]));
  }
  std::vector<Vec3> centres = {{0, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    centres.push_back(K[a]);
    centres.push_back(-K[a]);
  }
  OneLoopBispectrumTerms s;
  const auto add = [&](const Vec3& q, double w) {
    const double qm = mag(q);
    double Pq = P(qm), Pminus[3], Pplus[3], B0minus[3], F3qq[3];
    for (int a = 0; a < 3; ++a) {
      F3qq[a] = kernel_f3(K[a], q, -q);
      if (mag(K[a] + q) < 1e-6 || mag(K[a] - q) < 1e-6) return;
      Pminus[a] = P(mag(K[a] - q));
      Pplus[a] = P(mag(K[a] + q));
      B0minus[a] = fnl != 0 ? B0(mag(K[a]), qm, mag(K[a] - q)) : 0.0;
    }
    // B222 (paper eq. 23).
    s.B222 += w * 8 * kernel_f2(-q, q + K[0]) * kernel_f2(-q - K[0], q - K[1]) * kernel_f2(K[1] - q, q) * Pq *
              Pplus[0] * Pminus[1];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        if (a == b) continue;
        // B123^I, B123^II (first form), B113^II, B122^I (first form): ordered pairs.
        s.B123I += w * 6 * Pe[a] * kernel_f3(K[a], K[b] - q, q) * kernel_f2(K[b] - q, q) * Pminus[b] * Pq;
        s.B123II += w * 6 * Pe[a] * Pe[b] * kernel_f2(K[a], K[b]) * F3qq[a] * Pq;
        if (fnl != 0) {
          s.B113II += w * 3 * Pe[a] * kernel_f3(K[a], q, K[b] - q) * B0minus[b];
          s.B122I += w * 2 * Pe[a] * kernel_f2(K[a], K[b]) * kernel_f2(q, K[b] - q) * B0minus[b];
        }
      }
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      s.B114 += w * 12 * Pe[a] * Pe[b] * kernel_f4(q, -q, -K[a], -K[b]) * Pq;
      if (fnl == 0) continue;
      // B113^I = 3 B0 ∫ F3(k_c, q, −q) P(q) + 2 perm. (paper eq. 21).
      s.B113I += w * 3 * B0(t.k1, t.k2, t.k3) * F3qq[c] * Pq;
      // B122^II (paper eq. 20) with c as the linear side, a the next.
      s.B122II += w * 4 * kernel_f2(q, K[a] - q) * kernel_f2(K[c] + q, K[a] - q) *
                  B0(mag(K[c]), qm, mag(K[c] + q)) * P(mag(K[a] - q));
      // B112^II (paper eqs. 18, 9 and 3): the four momenta k_a, k_b, q, p = k_c − q.
      const Vec3 p = K[c] - q;
      const std::array<Vec3, 4> k4 = {K[a], K[b], q, p};
      const auto cut = [&](double k) { return k < k_ir ? 0.0 : Pphi(k); };
      const auto Pi = [&](int i) {
        return i < 2 ? Phe[i == 0 ? a : b] : cut(mag(k4[static_cast<std::size_t>(i)]));
      };
      double T = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          int others[2], n = 0;
          for (int l = 0; l < 4; ++l)
            if (l != i && l != j) others[n++] = l;
          // P(|k_i + k_o|): external (P_φ of the third side) when both are external, else internal.
          double sum_o = 0;
          for (const int o : others) {
            const Vec3 v = k4[static_cast<std::size_t>(i)] + k4[static_cast<std::size_t>(o)];
            sum_o += (i < 2 && o < 2) ? Pphi(mag(v)) : cut(mag(v));
          }
          T += Pi(i) * Pi(j) * sum_o;
        }
      T *= 4 * fnl * fnl * Me[a] * Me[b] * M(qm) * M(mag(p));
      s.B112II += w * kernel_f2(q, p) * T;
    }
  };
  const double norm = 1 / (8 * kPi * kPi * kPi);
  const double lo = std::log(1e-5), hi = std::log(60.0), cut = std::log(k_ir);
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int seg = 0; seg < 2; ++seg) {
      const double a = seg == 0 ? lo : cut, b = seg == 0 ? cut : hi;
      const int n = std::max(4, static_cast<int>(nr * (b - a) / (hi - lo)));
      for (int ir = 0; ir < n; ++ir) {
        const double x = std::exp(a + (ir + 0.5) * (b - a) / n);
        const double wr = x * x * x * (b - a) / n;
        for (int im = 0; im < nmu; ++im) {
          const double mu = -1 + (im + 0.5) * 2.0 / nmu, st = std::sqrt(1 - mu * mu);
          for (int ip = 0; ip < nphi; ++ip) {
            const double phi = (ip + 0.5) * kPi / nphi;
            const Vec3 q = centres[i] + Vec3{x * st * std::cos(phi), x * st * std::sin(phi), x * mu};
            bool nearest = true;
            for (std::size_t j = 0; j < centres.size() && nearest; ++j)
              if (j != i && dot(q - centres[j], q - centres[j]) < x * x) nearest = false;
            if (nearest) add(q, norm * wr * (2.0 / nmu) * (2 * kPi / nphi));
          }
        }
      }
    }
  return s;
}

std::array<double, 9> as_array(const OneLoopBispectrumTerms& l) {
  return {l.B222, l.B123I, l.B123II, l.B114, l.B112II, l.B122I, l.B122II, l.B113I, l.B113II};
}
const char* const kNames[9] = {"B222",  "B123I",  "B123II", "B114",  "B112II",
                               "B122I", "B122II", "B113I",  "B113II"};

// |a − b| within `rel` of |b| or `floor` (absolute).
void expect_terms_near(const OneLoopBispectrumTerms& a, const OneLoopBispectrumTerms& b, double rel,
                       double floor, const char* what) {
  const auto x = as_array(a), y = as_array(b);
  for (int i = 0; i < 9; ++i)
    EXPECT_LE(std::abs(x[i] - y[i]), std::max(rel * std::abs(y[i]), floor))
        << what << " " << kNames[i] << ": " << x[i] << " vs " << y[i];
}

const LinearPower& default_power() {
  static const LinearPower power{CosmologyParams{}};
  return power;
}

TEST(OneLoopBispectrum, AgreesWithAnIndependentQuadrature) {
  const TriangleSides shapes[4] = {{0.06, 0.06, 0.06},     // equilateral
                                   {0.012, 0.08, 0.08},    // squeezed
                                   {0.1, 0.1, 0.05},       // isosceles B(2k, 2k, k)
                                   {0.094, 0.141, 0.12}};  // generic
  double worst[9] = {0};
  for (const double z : {0.0, 1.0}) {
    const OneLoopBispectrumModel model(default_power(), z, 100.0, 0.2, kKir);
    for (const TriangleSides& t : shapes) {
      const OneLoopBispectrumResult r = model.evaluate(t);
      const OneLoopBispectrumTerms crude = crude_terms(default_power(), z, 100.0, t, kKir, 200, 32, 12);
      // 2% of each term, or 0.02% of B_tree when the term is small (the issue asks 0.2%).
      expect_terms_near(r.loop, crude, 0.02, 2e-4 * std::abs(r.tree.B_tree),
                        z == 0 ? "crude quadrature z = 0" : "crude quadrature z = 1");
      const auto x = as_array(r.loop), y = as_array(crude);
      for (int i = 0; i < 9; ++i)
        worst[i] = std::max(worst[i], std::abs(x[i] - y[i]) / std::max(std::abs(y[i]), 1e-300));
    }
  }
  std::printf("largest relative difference to the crude quadrature:");
  for (int i = 0; i < 9; ++i) std::printf(" %s %.2g", kNames[i], worst[i]);
  std::printf("\n");
}

}  // namespace
}  // namespace bispec

namespace bispec {
namespace {

TEST(OneLoopBispectrum, IntegralFormsEqualFactorisedForms) {
  // B123^II and B122^I as 3-D integrals (paper eqs. 25 and 19, first forms) against their forms with
  // P13 and P12 (second forms), which `evaluate` uses.
  const OneLoopBispectrumModel model(default_power(), 0.0, 100.0, 0.2, kKir);
  for (const TriangleSides& t : {TriangleSides{0.05, 0.07, 0.09}, TriangleSides{0.01, 0.1, 0.105}}) {
    const OneLoopBispectrumTerms integral = model.integral_forms(t);
    const OneLoopBispectrumResult factorised = model.evaluate(t);
    EXPECT_NEAR(integral.B123II, factorised.loop.B123II, 2e-3 * std::abs(factorised.loop.B123II));
    EXPECT_NEAR(integral.B122I, factorised.loop.B122I, 2e-3 * std::abs(factorised.loop.B122I));
  }
}

TEST(OneLoopBispectrum, ConvergedInResolution) {
  // Doubling every panel count changes no term by more than 0.5% (or 0.02% of B_tree).
  const TriangleSides t{0.094, 0.141, 0.12};
  const OneLoopBispectrumResult r1 =
      OneLoopBispectrumModel(default_power(), 0.0, 100.0, 0.2, kKir).evaluate(t);
  const OneLoopBispectrumResult r2 =
      OneLoopBispectrumModel(default_power(), 0.0, 100.0, 0.2, kKir, 2).evaluate(t);
  expect_terms_near(r1.loop, r2.loop, 5e-3, 2e-4 * std::abs(r2.tree.B_tree), "resolution 1 vs 2");
}

TEST(OneLoopBispectrum, ScalesWithGrowthAndFnl) {
  const TriangleSides t{0.03, 0.05, 0.06};
  const OneLoopBispectrumModel m0(default_power(), 0.0, 100.0, 0.1, kKir),
      m1(default_power(), 1.0, 100.0, 0.1, kKir), half(default_power(), 0.0, 50.0, 0.1, kKir),
      minus(default_power(), 0.0, -100.0, 0.1, kKir), gauss(default_power(), 0.0, 0.0, 0.1, kKir);
  const auto a0 = as_array(m0.evaluate(t).loop), a1 = as_array(m1.evaluate(t).loop);
  const auto ah = as_array(half.evaluate(t).loop), am = as_array(minus.evaluate(t).loop),
             ag = as_array(gauss.evaluate(t).loop);
  const Background& bg = default_power().background();
  const double ratio = bg.growth_factor(1.0) / bg.growth_factor(0.0);
  // Powers of D: Gaussian one-loop terms D⁶ (three P), B112^II D⁴ (T0 ∝ M⁴), B0 × P terms D⁵.
  const int power_of_D[9] = {6, 6, 6, 6, 4, 5, 5, 5, 5};
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(a1[i], a0[i] * std::pow(ratio, power_of_D[i]), 1e-6 * std::abs(a0[i])) << kNames[i];
    // Gaussian terms: independent of fNL; B112^II: ∝ fNL²; the rest: ∝ fNL.
    if (i < 4) {
      EXPECT_EQ(a0[i], ag[i]) << kNames[i];
    } else if (i == 4) {
      EXPECT_NEAR(ah[i], 0.25 * a0[i], 1e-9 * std::abs(a0[i])) << kNames[i];
      EXPECT_NEAR(am[i], a0[i], 1e-9 * std::abs(a0[i])) << kNames[i];
      EXPECT_EQ(ag[i], 0.0);
    } else {
      EXPECT_NEAR(ah[i], 0.5 * a0[i], 1e-9 * std::abs(a0[i])) << kNames[i];
      EXPECT_NEAR(am[i], -a0[i], 1e-9 * std::abs(a0[i])) << kNames[i];
      EXPECT_EQ(ag[i], 0.0);
    }
  }
}

// The suite integrates once and scales to its other redshifts: evaluating at z = 1 from the z = 0
// integrals scaled by growth_scaled must give what integrating at z = 1 gives, in every column.
TEST(OneLoopBispectrum, GrowthScaledIntegralsEqualIntegratingAtTheRedshift) {
  const Background& bg = default_power().background();
  for (const double z : {1.0, 2.0}) {
    const OneLoopBispectrumModel m0(default_power(), 0.0, 100.0, 0.16, kKir), mz(default_power(), z, 100.0, 0.16, kKir);
    const double ratio = bg.growth_factor(z) / bg.growth_factor(0.0);
    for (const TriangleSides& t : {TriangleSides{0.03, 0.05, 0.06}, TriangleSides{0.1, 0.1, 0.1},
                                   TriangleSides{0.01, 0.15, 0.155}}) {
      const OneLoopBispectrumResult direct = mz.evaluate(t);
      const OneLoopBispectrumResult scaled = mz.evaluate(t, growth_scaled(m0.integrals(t), ratio));
      const auto d = as_array(direct.loop), s = as_array(scaled.loop);
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(s[i], d[i], 1e-6 * std::abs(d[i]) + 1e-300) << kNames[i] << " z " << z;
      EXPECT_NEAR(scaled.B_1loop, direct.B_1loop, 1e-6 * std::abs(direct.B_1loop));
      EXPECT_NEAR(scaled.Q_1loop, direct.Q_1loop, 1e-6 * std::abs(direct.Q_1loop));
      EXPECT_EQ(scaled.tree.B_tree, direct.tree.B_tree);
    }
  }
}

TEST(OneLoopBispectrum, SymmetricUnderPermutationsOfTheSides) {
  const OneLoopBispectrumModel model(default_power(), 0.0, 100.0, 0.2, kKir);
  const OneLoopBispectrumResult r = model.evaluate({0.04, 0.07, 0.1});
  for (const TriangleSides& t : {TriangleSides{0.07, 0.1, 0.04}, TriangleSides{0.1, 0.04, 0.07}}) {
    const OneLoopBispectrumResult p = model.evaluate(t);
    // The quadrature nodes move with the sides, so equality holds to the quadrature's accuracy.
    expect_terms_near(p.loop, r.loop, 2e-3, 2e-5 * std::abs(r.tree.B_tree), "permuted sides");
    EXPECT_NEAR(p.Q_1loop, r.Q_1loop, 1e-3 * std::abs(r.Q_1loop));
  }
}

TEST(OneLoopBispectrum, ReducedBispectrumExpansion) {
  OneLoopBispectrumResult r;
  r.tree.B_tree = 6.0;
  r.loop.B222 = 1.2;
  for (int a = 0; a < 3; ++a) {
    r.P_lin[a] = 1.0 + a;
    r.dP[a] = 0.1 * (a + 1);
  }
  reduce_one_loop(r);
  // Σ = 1·2 + 1·3 + 2·3 = 11, Σ' = (1·0.2 + 0.1·2) + (1·0.3 + 0.1·3) + (2·0.3 + 0.2·3) = 2.2.
  EXPECT_NEAR(r.Q_tree, 6.0 / 11, 1e-14);
  EXPECT_NEAR(r.Q_1loop, 7.2 / 11 - 6.0 * 2.2 / 121, 1e-14);
}

TEST(OneLoopBispectrum, RefusesSidesOutsideTheModel) {
  const OneLoopBispectrumModel model(default_power(), 0.0, 0.0, 0.1, kKir);
  EXPECT_THROW(model.evaluate({0.2, 0.2, 0.2}), Error);
  EXPECT_THROW(OneLoopBispectrumModel(default_power(), 0.0, 100.0, 0.1, 0.0), Error);
  EXPECT_THROW(OneLoopBispectrumModel(default_power(), 0.0, 0.0, 0.1, -1.0), Error);
}

TEST(OneLoopBispectrum, NoInfraredCutoffIsNeededWithoutFnl) {
  // At fNL = 0 every non-Gaussian term vanishes, so the model needs no k_ir, and the Gaussian terms
  // agree with those of a model given one (the cutoff only adds a panel edge to the quadrature).
  const TriangleSides t{0.05, 0.06, 0.07};
  const OneLoopBispectrumResult none =
      OneLoopBispectrumModel(default_power(), 0.0, 0.0, 0.1, 0.0).evaluate(t);
  const OneLoopBispectrumResult cut =
      OneLoopBispectrumModel(default_power(), 0.0, 0.0, 0.1, kKir).evaluate(t);
  EXPECT_EQ(none.loop.B112II, 0.0);
  EXPECT_EQ(none.loop.B122II, 0.0);
  EXPECT_EQ(none.loop.B113II, 0.0);
  EXPECT_NEAR(none.loop.B222, cut.loop.B222, 2e-3 * std::abs(cut.loop.B222));
  EXPECT_NEAR(none.loop.B123I, cut.loop.B123I, 2e-3 * std::abs(cut.loop.B123I));
  EXPECT_NEAR(none.loop.B114, cut.loop.B114, 2e-3 * std::abs(cut.loop.B114));
  EXPECT_GT(none.loop.B222, 0.0);
}

}  // namespace
}  // namespace bispec
