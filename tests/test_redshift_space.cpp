// Tree-level redshift-space theory (docs/theory.md, "Redshift space") against
// independent computations: Kaiser's multipoles against a direct μ integral, the bispectrum
// multipoles against an orientation average done in another frame with the kernels of the
// independent SPT recursion (kernels.hpp), the primordial term against the closed-form average of
// Z1³, and the f = 0 limit against the real-space tree level.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "bispec/core/error.hpp"
#include "bispec/theory/kernels.hpp"
#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/redshift_space.hpp"
#include "bispec/theory/tree_level.hpp"

namespace bispec {
namespace {

constexpr double kPi = 3.14159265358979323846;

double norm(const Vec3& v) { return std::sqrt(dot(v, v)); }

// Gauss–Legendre nodes on [−1, 1] by Newton's method on P_n (independent of src/theory's table).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-15) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

double legendre_by_recursion(int ell, double mu) {
  double p0 = 1, p1 = mu;
  if (ell == 0) return 1;
  for (int k = 2; k <= ell; ++k) {
    const double p2 = ((2 * k - 1) * mu * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// The triangle as vectors in a tilted frame (k1 + k2 + k3 = 0), and B_s from the vector form of the
// SCF99 kernels with F2, G2 from the SPT recursion: Z2 = F2 + f μ² G2 + (f/2)(k·n̂)[(k1·n̂)/k1² Z1(k2)
// + (k2·n̂)/k2² Z1(k1)], k = k1 + k2.
struct VectorTriangle {
  std::array<Vec3, 3> k;
};
VectorTriangle tilted(const TriangleSides& t) {
  const double c = (t.k3 * t.k3 - t.k1 * t.k1 - t.k2 * t.k2) / (2 * t.k1 * t.k2);
  const double s = std::sqrt(1 - c * c);
  Vec3 a = {t.k1, 0, 0}, b = {t.k2 * c, t.k2 * s, 0};
  // An arbitrary rotation, so that nothing is aligned with the quadrature's polar axis.
  const double alpha = 0.7, beta = 1.1;
  const auto rotate = [&](const Vec3& v) {
    const Vec3 r1 = {v[0], std::cos(alpha) * v[1] - std::sin(alpha) * v[2],
                     std::sin(alpha) * v[1] + std::cos(alpha) * v[2]};
    return Vec3{std::cos(beta) * r1[0] + std::sin(beta) * r1[2], r1[1],
                -std::sin(beta) * r1[0] + std::cos(beta) * r1[2]};
  };
  a = rotate(a);
  b = rotate(b);
  return {{a, b, -(a + b)}};
}

double vector_bs(const VectorTriangle& tri, const Vec3& n, double f, const LinearPower& power, double z,
                 double B0) {
  double Z1[3], P[3];
  for (int i = 0; i < 3; ++i) {
    const double mu = dot(tri.k[i], n) / norm(tri.k[i]);
    Z1[i] = 1 + f * mu * mu;
    P[i] = power.linear(norm(tri.k[i]), z);
  }
  double B = Z1[0] * Z1[1] * Z1[2] * B0;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const Vec3& ka = tri.k[a];
    const Vec3& kb = tri.k[b];
    const Vec3 q[2] = {ka, kb};
    const KernelPair fg = symmetric_kernels(q, 2);
    const Vec3 sum = ka + kb;
    const double mu = dot(sum, n) / norm(sum);
    const double Z2 =
        fg.F + f * mu * mu * fg.G +
        0.5 * f * dot(sum, n) * (dot(ka, n) / dot(ka, ka) * Z1[b] + dot(kb, n) / dot(kb, kb) * Z1[a]);
    B += 2 * Z2 * Z1[a] * Z1[b] * P[a] * P[b];
  }
  return B;
}

TEST(RedshiftSpace, KaiserMultipolesAreTheLegendreIntegralsOfKaiser) {
  std::vector<double> x, w;
  gauss_legendre(12, x, w);
  for (const double f : {0.0, 0.48, 0.97}) {
    for (const int ell : kMultipoleOrders) {
      double integral = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        integral += w[i] * std::pow(1 + f * x[i] * x[i], 2) * 1000.0 * legendre_by_recursion(ell, x[i]);
      EXPECT_NEAR(kaiser_multipole(ell, 1000.0, f), (2 * ell + 1) / 2.0 * integral, 1e-9)
          << "f " << f << " ell " << ell;
    }
    // The ratio the measurements are compared with.
    EXPECT_NEAR(kaiser_multipole(2, 1000.0, f) / kaiser_multipole(0, 1000.0, f),
                (4 * f / 3 + 4 * f * f / 7) / (1 + 2 * f / 3 + f * f / 5), 1e-14);
  }
}

// The closed forms of L_0 ... L_6 and L_8 (Abramowitz & Stegun Table 22.9).
double legendre_closed_form(int ell, double mu) {
  const double m2 = mu * mu, m4 = m2 * m2, m6 = m4 * m2;
  switch (ell) {
    case 0: return 1;
    case 1: return mu;
    case 2: return (3 * m2 - 1) / 2;
    case 3: return (5 * m2 - 3) * mu / 2;
    case 4: return (35 * m4 - 30 * m2 + 3) / 8;
    case 5: return (63 * m4 - 70 * m2 + 15) * mu / 8;
    case 6: return (231 * m6 - 315 * m4 + 105 * m2 - 5) / 16;
    default: return (6435 * m6 * m2 - 12012 * m6 + 6930 * m4 - 1260 * m2 + 35) / 128;  // ell = 8
  }
}

TEST(RedshiftSpace, LegendrePolynomialsAndUnsupportedOrders) {
  for (const double mu : {-1.0, -0.7, -0.3, 0.0, 0.25, 0.6, 0.9, 1.0})
    for (const int ell : {0, 1, 2, 3, 4, 5, 6, 8})
      EXPECT_NEAR(legendre(ell, mu), legendre_closed_form(ell, mu), 1e-14) << "ell " << ell << " mu " << mu;
  EXPECT_THROW(legendre(-1, 0.5), Error);
}

TEST(RedshiftSpace, LegendreUpToHasTheBitsOfEachOrder) {
  double values[9];
  for (const double mu : {-1.0, -0.7, -0.3, 0.0, 0.1234567, 0.25, 0.6, 0.9, 1.0})
    for (int top = 0; top <= 8; ++top) {
      legendre_up_to(top, mu, values);
      for (int ell = 0; ell <= top; ++ell) EXPECT_EQ(values[ell], legendre(ell, mu)) << "ell " << ell << " mu " << mu;
    }
  EXPECT_THROW(legendre_up_to(-1, 0.5, values), Error);
}

TEST(RedshiftSpace, LegCosinesAreThoseOfTheVectors) {
  const TriangleSides t{0.05, 0.08, 0.1};
  const double c = (t.k3 * t.k3 - t.k1 * t.k1 - t.k2 * t.k2) / (2 * t.k1 * t.k2);
  const Vec3 k1 = {0, 0, t.k1}, k2 = {t.k2 * std::sqrt(1 - c * c), 0, t.k2 * c};
  const Vec3 k3 = -(k1 + k2);
  for (const double mu1 : {-0.9, 0.1, 0.7})
    for (const double phi : {0.3, 2.0, 5.5}) {
      const double s = std::sqrt(1 - mu1 * mu1);
      const Vec3 n = {s * std::cos(phi), s * std::sin(phi), mu1};
      const LegCosines mu = leg_cosines(t, mu1, phi);
      EXPECT_NEAR(mu.mu1, dot(k1, n) / t.k1, 1e-14);
      EXPECT_NEAR(mu.mu2, dot(k2, n) / t.k2, 1e-14);
      EXPECT_NEAR(mu.mu3, dot(k3, n) / t.k3, 1e-13);
    }
}

class RedshiftSpaceModel : public ::testing::Test {
 protected:
  CosmologyParams params;
  LinearPower power{params};
};

TEST_F(RedshiftSpaceModel, MultipolesEqualAnOrientationAverageInAnotherFrame) {
  const double z = 0.5;
  for (const double fnl : {0.0, 100.0}) {
    const TreeLevelModel real(power, z, fnl);
    const RedshiftSpaceTreeModel rsd(real, power, z);
    const double f = power.background().growth_rate(z);
    std::vector<double> x, w;
    gauss_legendre(20, x, w);
    const int azimuths = 40;
    for (const TriangleSides t : {TriangleSides{0.05, 0.05, 0.05}, TriangleSides{0.03, 0.07, 0.09},
                                  TriangleSides{0.02, 0.1, 0.1}, TriangleSides{0.1, 0.1, 0.19}}) {
      const VectorTriangle tri = tilted(t);
      const double B0 = real.primordial(t);
      constexpr std::size_t kOrders = kMultipoleOrders.size();
      double expected[kOrders][3] = {};
      for (std::size_t i = 0; i < x.size(); ++i)
        for (int p = 0; p < azimuths; ++p) {
          const double phi = 2 * kPi * p / azimuths, s = std::sqrt(1 - x[i] * x[i]);
          const Vec3 n = {s * std::cos(phi), s * std::sin(phi), x[i]};
          const double B = vector_bs(tri, n, f, power, z, B0);
          for (std::size_t o = 0; o < kOrders; ++o)
            for (int j = 0; j < 3; ++j)
              expected[o][j] += (2 * kMultipoleOrders[o] + 1) * w[i] / (2.0 * azimuths) * B *
                                legendre_by_recursion(kMultipoleOrders[o], dot(tri.k[j], n) / norm(tri.k[j]));
        }
      const RedshiftSpaceBispectrum got = rsd.multipoles(t);
      for (std::size_t o = 0; o < kOrders; ++o)
        for (int j = 0; j < 3; ++j)
          EXPECT_NEAR(got.B[o][j], expected[o][j], 1e-10 * std::fabs(expected[0][0]))
              << "fnl " << fnl << " ell " << kMultipoleOrders[o] << " leg " << j + 1 << " k " << t.k1 << " " << t.k2 << " "
              << t.k3;
    }
  }
}

TEST_F(RedshiftSpaceModel, PrimordialTermIsTheClosedFormAverageOfZ1Cubed) {
  // ⟨(â·n̂)²⟩ = 1/3, ⟨(â·n̂)²(b̂·n̂)²⟩ = (1 + 2 c_ab²)/15 and
  // ⟨(â·n̂)²(b̂·n̂)²(ĉ·n̂)²⟩ = [1 + 2(c_ab² + c_bc² + c_ca²) + 8 c_ab c_bc c_ca]/105 for unit vectors.
  // With fNL the monopole gains Z1³ B0, and F2 ... terms do not depend on fNL: the difference of two
  // fNL values isolates ⟨Z1 Z1 Z1⟩ B0.
  const double z = 1.0;
  const TreeLevelModel gaussian(power, z, 0.0), ng(power, z, 100.0);
  const RedshiftSpaceTreeModel rsd0(gaussian, power, z), rsd1(ng, power, z);
  const double f = rsd0.growth_rate();
  for (const TriangleSides t : {TriangleSides{0.04, 0.05, 0.06}, TriangleSides{0.01, 0.08, 0.085}}) {
    const VectorTriangle tri = tilted(t);
    double c[3];  // c_12, c_23, c_31
    for (int a = 0; a < 3; ++a) {
      const Vec3& u = tri.k[a];
      const Vec3& v = tri.k[(a + 1) % 3];
      c[a] = dot(u, v) / (norm(u) * norm(v));
    }
    const double mean_z1_cubed =
        1 + f + f * f * (3 + 2 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2])) / 15 +
        f * f * f * (1 + 2 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) + 8 * c[0] * c[1] * c[2]) / 105;
    const double difference = rsd1.multipoles(t).monopole() - rsd0.multipoles(t).monopole();
    EXPECT_NEAR(difference, mean_z1_cubed * ng.primordial(t), 1e-10 * std::fabs(difference));
  }
}

TEST_F(RedshiftSpaceModel, NoGrowthRateIsRealSpace) {
  // f → 0 through Ωm → ... is not available, so compare at the level of B_s: with every μ = 0 (line
  // of sight perpendicular to the triangle's plane) Z1 = 1, Z2 = F2, and B_s is the real-space tree.
  const double z = 0.0;
  const TreeLevelModel real(power, z, 50.0);
  const RedshiftSpaceTreeModel rsd(real, power, z);
  const TriangleSides t{0.03, 0.05, 0.07};
  LegCosines perpendicular;
  EXPECT_NEAR(rsd.at(t, perpendicular), real.evaluate(t).B_tree, 1e-12 * std::fabs(real.evaluate(t).B_tree));
  // The monopole exceeds the real-space tree (all Z's ≥ their real-space values for f > 0 here), the
  // legs' ℓ = 0 agree, and an equilateral triangle's multipoles are the same on every leg.
  const RedshiftSpaceBispectrum m = rsd.multipoles(t);
  EXPECT_GT(m.monopole(), real.evaluate(t).B_tree);
  EXPECT_NEAR(m.B[0][1], m.B[0][0], 1e-12 * m.B[0][0]);
  EXPECT_NEAR(m.B[0][2], m.B[0][0], 1e-12 * m.B[0][0]);
  const RedshiftSpaceBispectrum e = rsd.multipoles({0.05, 0.05, 0.05});
  for (std::size_t l = 1; l < kMultipoleOrders.size(); ++l) {
    EXPECT_NEAR(e.B[l][1], e.B[l][0], 1e-10 * e.B[0][0]);
    EXPECT_NEAR(e.B[l][2], e.B[l][0], 1e-10 * e.B[0][0]);
  }
}

}  // namespace
}  // namespace bispec
