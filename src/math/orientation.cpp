#include "bispec/math/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bispec/core/error.hpp"
#include "bispec/math/quadrature.hpp"

namespace bispec {

namespace {

constexpr double kPi = 3.141592653589793;

}  // namespace

double cos_theta12(const TriangleSides& t) {
  if (!(t.k1 > 0) || !(t.k2 > 0) || !(t.k3 > 0) || !std::isfinite(t.k1 + t.k2 + t.k3)) {
    std::ostringstream what;
    what << "triangle sides must be finite and > 0, got " << t.k1 << " " << t.k2 << " " << t.k3;
    throw Error(what.str());
  }
  const double mu = (t.k3 * t.k3 - t.k1 * t.k1 - t.k2 * t.k2) / (2.0 * t.k1 * t.k2);
  if (std::abs(mu) > 1.0 + 1e-6) {
    std::ostringstream what;
    what << "sides " << t.k1 << " " << t.k2 << " " << t.k3 << " do not close a triangle";
    throw Error(what.str());
  }
  return std::clamp(mu, -1.0, 1.0);
}

LegCosines leg_cosines(const TriangleSides& t, double mu1, double phi) {
  // Frame: k̂1 = ẑ, k̂2 = (sin θ12, 0, cos θ12), n̂ = (sin ω cos φ, sin ω sin φ, cos ω).
  const double c12 = cos_theta12(t);
  const double s12 = std::sqrt(std::fmax(0.0, 1 - c12 * c12));
  const double sin_omega = std::sqrt(std::fmax(0.0, 1 - mu1 * mu1));
  LegCosines mu;
  mu.mu1 = mu1;
  mu.mu2 = c12 * mu1 + s12 * sin_omega * std::cos(phi);
  // k3 = −(k1 + k2) (docs/conventions.md: Triangles).
  mu.mu3 = -(t.k1 * mu.mu1 + t.k2 * mu.mu2) / t.k3;
  return mu;
}

void for_each_orientation(const TriangleSides& t, std::size_t panels, int azimuths,
                          const std::function<void(const LegCosines&, double)>& visit) {
  // Gauss–Legendre weights sum to 2 over μ1, the φ nodes to 2π: w = w_GL / (2 A).
  math::for_each_node(-1.0, 1.0, panels, [&](double mu1, double w) {
    for (int p = 0; p < azimuths; ++p) {
      const double phi = 2 * kPi * (p + 0.5) / azimuths;
      visit(leg_cosines(t, mu1, phi), w / (2.0 * azimuths));
    }
  });
}

double average_over_cosine(const std::function<double(double)>& g, std::size_t panels) {
  return 0.5 * math::integrate(g, -1.0, 1.0, panels);
}

}  // namespace bispec
