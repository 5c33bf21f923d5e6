// Which triangle rows make up each of the paper's shape sets (paper §4, docs/conventions.md: Realization suites).
#include "bispec/combine/shape_sets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <tuple>

namespace bispec {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Δk in h/Mpc (docs/conventions.md: Shells: dk in units of k_f = 2π/L).
double bin_width(const CombinedMeasurement& c) { return c.dk * 2 * kPi / c.box_size; }

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::vector<std::size_t> rows_where(const CombinedBispectrum& b,
                                    const std::function<bool(std::size_t)>& keep) {
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < b.size(); ++r)
    if (keep(r)) rows.push_back(r);
  // By bins, whatever order the rows came in.
  std::sort(rows.begin(), rows.end(), [&](std::size_t x, std::size_t y) {
    return std::make_tuple(b.i1[x], b.i2[x], b.i3[x]) < std::make_tuple(b.i1[y], b.i2[y], b.i3[y]);
  });
  return rows;
}

// The bispectrum bin whose [k_lo, k_hi) holds k, or −1 with the reason in `why`.
int bispectrum_bin(const CombinedMeasurement& c, double k, const std::string& label, std::string& why) {
  const CombinedPower& p = c.power;
  const std::string named = label + " = " + number(k) + " h/Mpc";
  if (p.size() == 0 || k < p.k_lo.front()) {
    why = named + " is below kmin = " + number(c.kmin) + " h/Mpc";
    return -1;
  }
  for (std::size_t b = 0; b < p.size(); ++b)
    if (p.k_lo[b] <= k && k < p.k_hi[b]) {
      // Bispectrum bins end at kmax; P bins run on to k_Ny.
      if (p.k_hi[b] > c.kmax * (1 + 1e-9)) break;
      return static_cast<int>(b);
    }
  why = named + " is at or above kmax = " + number(c.kmax) + " h/Mpc";
  return -1;
}

}  // namespace

ShapeSet equilateral_set(const CombinedMeasurement& c) {
  const CombinedBispectrum& b = c.bispectrum;
  ShapeSet set;
  set.name = "equilateral";
  set.description = "equilateral B(k,k,k): rows i1 = i2 = i3, by k";
  set.rows = rows_where(b, [&](std::size_t r) { return b.i1[r] == b.i2[r] && b.i2[r] == b.i3[r]; });
  if (set.rows.empty()) set.why_empty = "no triangle rows";
  return set;
}

ShapeSet isosceles_set(const CombinedMeasurement& c) {
  const CombinedBispectrum& b = c.bispectrum;
  const double tolerance = 1e-6 * bin_width(c);
  ShapeSet set;
  set.name = "isosceles";
  set.description =
      "isosceles B(2k,2k,k): rows with i2 = i3 and bin centre k2 = 2 k1, by k = k1 (the smaller side)";
  set.rows = rows_where(b, [&](std::size_t r) {
    return b.i2[r] == b.i3[r] && b.i1[r] != b.i2[r] && std::abs(b.k2[r] - 2 * b.k1[r]) < tolerance;
  });
  if (set.rows.empty()) {
    const bool default_kmin = std::abs(c.kmin - bin_width(c) / 2) < tolerance;
    set.why_empty = default_kmin
                        ? "no triangle with bin centres (2k, 2k, k) up to kmax = " + number(c.kmax) + " h/Mpc"
                        : "no bin centre is twice another (kmin = " + number(c.kmin) +
                              " h/Mpc is not dk/2, so centres are not multiples of dk)";
  }
  return set;
}

ShapeSet squeezed_set(const CombinedMeasurement& c) {
  const CombinedBispectrum& b = c.bispectrum;
  ShapeSet set;
  set.name = "squeezed";
  set.description = "squeezed B(dk,k,k): rows i1 = 0 (the first bin), i2 = i3, by k";
  set.rows = rows_where(b, [&](std::size_t r) { return b.i1[r] == 0 && b.i2[r] == b.i3[r]; });
  if (set.rows.empty()) set.why_empty = "no triangle rows with the first bin and two equal sides";
  return set;
}

ShapeSet generic_set(const CombinedMeasurement& c, double k1, double k2, const std::string& name) {
  const CombinedBispectrum& b = c.bispectrum;
  ShapeSet set;
  set.name = name;
  set.generic = true;
  std::string why;
  const int bin1 = bispectrum_bin(c, k1, "k1", why);
  const int bin2 = bin1 < 0 ? -1 : bispectrum_bin(c, k2, "k2", why);
  std::ostringstream description;
  description << "generic B(k1,k2,theta) with k1 = " << number(k1) << ", k2 = " << number(k2) << " h/Mpc";
  if (bin1 >= 0 && bin2 >= 0) {
    const CombinedPower& p = c.power;
    description << " (bins " << bin1 << " [" << number(p.k_lo[bin1]) << ", " << number(p.k_hi[bin1])
                << ") and " << bin2 << " [" << number(p.k_lo[bin2]) << ", " << number(p.k_hi[bin2])
                << ")), by the effective angle theta between those two legs";
  }
  set.description = description.str();
  if (bin1 < 0 || bin2 < 0) {
    set.why_empty = why;
    return set;
  }

  std::vector<std::pair<double, std::size_t>> by_angle;
  for (std::size_t r = 0; r < b.size(); ++r) {
    const std::array<int, 3> bins = {b.i1[r], b.i2[r], b.i3[r]};
    const std::array<double, 3> sides = {b.k1_eff[r], b.k2_eff[r], b.k3_eff[r]};
    int leg1 = -1, leg2 = -1;
    for (int a = 0; a < 3 && leg2 < 0; ++a) {
      if (bins[a] != bin1) continue;
      for (int d = 0; d < 3; ++d)
        if (d != a && bins[d] == bin2) {
          leg1 = a, leg2 = d;
          break;
        }
    }
    if (leg2 < 0) continue;
    const double q1 = sides[leg1], q2 = sides[leg2], q3 = sides[3 - leg1 - leg2];
    // docs/conventions.md: Triangles: θ between the vectors of the two legs, with q1 + q2 + q3 = 0 (θ → π squeezed).
    const double cosine = std::clamp((q3 * q3 - q1 * q1 - q2 * q2) / (2 * q1 * q2), -1.0, 1.0);
    by_angle.emplace_back(std::acos(cosine), r);
  }
  std::sort(by_angle.begin(), by_angle.end());
  for (const auto& [theta, r] : by_angle) {
    set.rows.push_back(r);
    set.theta.push_back(theta);
  }
  if (set.rows.empty()) set.why_empty = "no triangle row holds both bins";
  return set;
}

std::vector<std::pair<double, double>> paper_generic_pairs() { return {{0.094, 0.141}, {0.14, 0.15}}; }

std::vector<ShapeSet> shape_sets(const CombinedMeasurement& c,
                                 const std::vector<std::pair<double, double>>& generic) {
  std::vector<ShapeSet> sets = {equilateral_set(c), isosceles_set(c), squeezed_set(c)};
  for (std::size_t g = 0; g < generic.size(); ++g)
    sets.push_back(generic_set(c, generic[g].first, generic[g].second, "generic" + std::to_string(g + 1)));
  return sets;
}

std::string shape_set_path(const std::string& output, const std::string& name) {
  std::string stem = output;
  for (const std::string extension : {".h5", ".hdf5"})
    if (stem.size() > extension.size() &&
        stem.compare(stem.size() - extension.size(), extension.size(), extension) == 0) {
      stem.resize(stem.size() - extension.size());
      break;
    }
  return stem + "." + name + ".txt";
}

}  // namespace bispec
