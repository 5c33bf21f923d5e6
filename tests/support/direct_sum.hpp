#pragma once
// Test-only reference estimator: a separable DFT of the whole field and a brute-force loop over
// every pair of modes (q1, q2) with q3 = −q1 − q2, written without any of bispec's binning, FFT or
// triangle code, so that the FFT estimator can be checked against it.
#include <cmath>
#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

namespace bispec::testing {

struct DirectMode {
  int nx, ny, nz;
  std::int64_t n2;
};

struct DirectTriangle {
  std::int64_t count = 0;
  double weight = 0;  // Σ w1 w2 w3 (= count without weights)
  double sum_re = 0;  // Σ w1 w2 w3 Re(δ1 δ2 δ3)
  double q1 = 0, q2 = 0, q3 = 0, cos12 = 0;  // sums over fundamental triangles, weighted by w1 w2 w3
};

// A weight on one leg's modes, w(nx, ny, nz).
using DirectWeight = std::function<double(int, int, int)>;

// L_ell(mu) about `axis` (0, 1, 2 = x, y, z) for ell = 2, 4, 6, written from the polynomials' formulas
// (docs/conventions.md: Redshift space).
inline DirectWeight legendre_reference(int ell, int axis) {
  return [ell, axis](int x, int y, int z) {
    const double along = axis == 0 ? x : axis == 1 ? y : z;
    const double mu2 = along * along / static_cast<double>(x * x + y * y + z * z);
    if (ell == 2) return 1.5 * mu2 - 0.5;
    if (ell == 4) return (35.0 * mu2 * mu2 - 30.0 * mu2 + 3.0) / 8.0;
    return (231.0 * mu2 * mu2 * mu2 - 315.0 * mu2 * mu2 + 105.0 * mu2 - 5.0) / 16.0;  // ell = 6
  };
}

class DirectSum {
 public:
  // values: n^3 real field in C order. Computes δ_n = (1/N^3) Σ_x δ(x) e^{-2πi n·x/N} for all n.
  DirectSum(const std::vector<double>& values, int n) : n_(n), modes_(values.size()) {
    const double two_pi = 6.283185307179586476925;
    std::vector<std::complex<double>> tw(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) tw[static_cast<std::size_t>(k)] = std::polar(1.0, -two_pi * k / n);
    std::vector<std::complex<double>> a(values.begin(), values.end()), b(values.size());
    // Three passes of a 1-D DFT, each along one axis (index stride 1, n, n^2).
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t stride = axis == 0 ? static_cast<std::size_t>(n) * n : axis == 1 ? n : 1;
      for (std::size_t base = 0; base < a.size(); ++base) {
        if ((base / stride) % n != 0) continue;  // base has index 0 along this axis
        for (int k = 0; k < n; ++k) {
          std::complex<double> s = 0;
          for (int x = 0; x < n; ++x) s += a[base + x * stride] * tw[static_cast<std::size_t>((k * x) % n)];
          b[base + k * stride] = s;
        }
      }
      a.swap(b);
    }
    const double norm = 1.0 / (static_cast<double>(n) * n * n); (void)0;
    for (std::size_t i = 0; i < a.size(); ++i) modes_[i] = a[i] * norm;
  }

  std::complex<double> mode(int nx, int ny, int nz) const {
    auto wrap = [this](int k) { return ((k % n_) + n_) % n_; };
    return modes_[(static_cast<std::size_t>(wrap(nx)) * n_ + wrap(ny)) * n_ + wrap(nz)];
  }

  // All modes of the full grid n_d ∈ [−N/2, N/2) with lo ≤ |n| < hi (edges in units of k_f).
  std::vector<DirectMode> shell(double lo, double hi) const {
    std::vector<DirectMode> out;
    for (int x = -n_ / 2; x < n_ / 2; ++x)
      for (int y = -n_ / 2; y < n_ / 2; ++y)
        for (int z = -n_ / 2; z < n_ / 2; ++z) {
          const std::int64_t n2 = std::int64_t(x) * x + std::int64_t(y) * y + std::int64_t(z) * z;
          if (n2 > 0 && static_cast<double>(n2) >= lo * lo && static_cast<double>(n2) < hi * hi) out.push_back({x, y, z, n2});
        }
    return out;
  }

  // Mean power V Σ|δ|^2 / M over a shell, and its mode count.
  double power(const std::vector<DirectMode>& s, double volume) const { return cross_power(*this, s, volume); }
  // Mean cross power V Σ w Re(δ other^*) / M over a shell, w = 1 unless a mode weight is given.
  double cross_power(const DirectSum& other, const std::vector<DirectMode>& s, double volume,
                     const DirectWeight& w = DirectWeight()) const {
    double sum = 0;
    for (const auto& m : s)
      sum += (w ? w(m.nx, m.ny, m.nz) : 1.0) * (mode(m.nx, m.ny, m.nz) * std::conj(other.mode(m.nx, m.ny, m.nz))).real();
    return volume * sum / static_cast<double>(s.size());
  }

  DirectTriangle triangle(const std::vector<DirectMode>& s1, const std::vector<DirectMode>& s2, double lo3,
                          double hi3) const {
    return cross_triangle(*this, *this, s1, s2, lo3, hi3);
  }

  // The triangles with q1 from this field's shell s1, q2 from `second`'s shell s2 and q3 from
  // `third`'s shell [lo3, hi3), each leg's modes weighted by w (none: 1).
  DirectTriangle cross_triangle(const DirectSum& second, const DirectSum& third, const std::vector<DirectMode>& s1,
                                const std::vector<DirectMode>& s2, double lo3, double hi3,
                                const DirectWeight& w1 = {}, const DirectWeight& w2 = {},
                                const DirectWeight& w3 = {}) const {
    DirectTriangle t;
    for (const auto& a : s1)
      for (const auto& b : s2) {
        const int x = -a.nx - b.nx, y = -a.ny - b.ny, z = -a.nz - b.nz;
        const std::int64_t n2 = std::int64_t(x) * x + std::int64_t(y) * y + std::int64_t(z) * z;
        if (n2 == 0 || static_cast<double>(n2) < lo3 * lo3 || static_cast<double>(n2) >= hi3 * hi3) continue;
        ++t.count;
        const double w = (w1 ? w1(a.nx, a.ny, a.nz) : 1.0) * (w2 ? w2(b.nx, b.ny, b.nz) : 1.0) * (w3 ? w3(x, y, z) : 1.0);
        t.weight += w;
        t.sum_re += w * (mode(a.nx, a.ny, a.nz) * second.mode(b.nx, b.ny, b.nz) * third.mode(x, y, z)).real();
        const double q1 = std::sqrt(double(a.n2)), q2 = std::sqrt(double(b.n2)), q3 = std::sqrt(double(n2));
        t.q1 += w * q1;
        t.q2 += w * q2;
        t.q3 += w * q3;
        t.cos12 += w * (a.nx * b.nx + a.ny * b.ny + a.nz * b.nz) / (q1 * q2);
      }
    return t;
  }

 private:
  int n_;
  std::vector<std::complex<double>> modes_;
};

}  // namespace bispec::testing
