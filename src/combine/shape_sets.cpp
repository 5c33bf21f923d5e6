// Which triangle rows make up each of the paper's shape sets (paper §4, docs/conventions.md: Realization
// suites), in one measurement or a combined suite alike.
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
double bin_width(const ShapeSetSource& c) { return c.dk * 2 * kPi / c.box_size; }

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::vector<std::size_t> rows_where(const TriangleRows& b, const std::function<bool(std::size_t)>& keep) {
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
int bispectrum_bin(const ShapeSetSource& c, double k, const std::string& label, std::string& why) {
  const std::string named = label + " = " + number(k) + " h/Mpc";
  if (c.k_lo.empty() || k < c.k_lo.front()) {
    why = named + " is below kmin = " + number(c.kmin) + " h/Mpc";
    return -1;
  }
  for (std::size_t b = 0; b < c.k_lo.size() && b < c.k_hi.size(); ++b)
    if (c.k_lo[b] <= k && k < c.k_hi[b]) {
      // Bispectrum bins end at kmax; P bins run on to k_Ny.
      if (c.k_hi[b] > c.kmax * (1 + 1e-9)) break;
      return static_cast<int>(b);
    }
  why = named + " is at or above kmax = " + number(c.kmax) + " h/Mpc";
  return -1;
}

// Why the generic rows' θ_eff cover what they do: the third side closes the triangle, so it grows as
// θ falls (docs/conventions.md: Triangles), and bispectrum bins end at kmax.
std::string theta_range(const ShapeSetSource& c, double c1, double c2, const std::vector<double>& theta) {
  std::ostringstream out;
  out.precision(3);
  out << "theta_eff/pi from " << theta.front() / kPi << " to " << theta.back() / kPi << ": ";
  // k3² = c1² + c2² + 2 c1 c2 cos θ with the bin centres; k3 ≤ kmax bounds θ from below.
  const double cosine = (c.kmax * c.kmax - c1 * c1 - c2 * c2) / (2 * c1 * c2);
  if (cosine < 1)
    out << "the third side |k1 + k2| must stay below kmax = " << c.kmax
        << " h/Mpc, so theta >= " << std::acos(std::max(cosine, -1.0)) / kPi << " pi at the bin centres";
  else
    out << "k1 + k2 is below kmax = " << c.kmax << " h/Mpc, so theta reaches 0";
  out << "; the flattest triangles of bins dk = " << bin_width(c)
      << " h/Mpc wide average to an effective angle below pi";
  return out.str();
}

}  // namespace

ShapeSetSource::ShapeSetSource(const CombinedMeasurement& c)
    : triangles(c.bispectrum),
      k_lo(c.power.k_lo),
      k_hi(c.power.k_hi),
      box_size(c.box_size),
      dk(c.dk),
      kmin(c.kmin),
      kmax(c.kmax) {}

ShapeSetSource::ShapeSetSource(const Measurement& m)
    : triangles(m.bispectrum()),
      k_lo(m.power().k_lo),
      k_hi(m.power().k_hi),
      box_size(m.box_size),
      dk(m.dk),
      kmin(m.kmin),
      kmax(m.kmax) {}

ShapeSet equilateral_set(const ShapeSetSource& c) {
  const TriangleRows& b = c.triangles;
  ShapeSet set;
  set.name = "equilateral";
  set.x_column = "k1_eff";
  set.description = "equilateral B(k,k,k): rows i1 = i2 = i3, by k";
  set.rows = rows_where(b, [&](std::size_t r) { return b.i1[r] == b.i2[r] && b.i2[r] == b.i3[r]; });
  if (set.rows.empty()) set.why_empty = "no triangle rows";
  return set;
}

ShapeSet isosceles_set(const ShapeSetSource& c) {
  const TriangleRows& b = c.triangles;
  const double tolerance = 1e-6 * bin_width(c);
  ShapeSet set;
  set.name = "isosceles";
  set.x_column = "k1_eff";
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

ShapeSet squeezed_set(const ShapeSetSource& c) {
  const TriangleRows& b = c.triangles;
  ShapeSet set;
  set.name = "squeezed";
  set.x_column = "k2_eff";
  set.description = "squeezed B(dk,k,k): rows i1 = 0 (the first bin), i2 = i3, by k";
  set.rows = rows_where(b, [&](std::size_t r) { return b.i1[r] == 0 && b.i2[r] == b.i3[r]; });
  if (set.rows.empty()) set.why_empty = "no triangle rows with the first bin and two equal sides";
  return set;
}

ShapeSet generic_set(const ShapeSetSource& c, double k1, double k2, const std::string& name) {
  const TriangleRows& b = c.triangles;
  ShapeSet set;
  set.name = name;
  set.generic = true;
  set.x_column = "theta_eff_over_pi";
  set.k1 = k1;
  set.k2 = k2;
  std::string why;
  const int bin1 = bispectrum_bin(c, k1, "k1", why);
  const int bin2 = bin1 < 0 ? -1 : bispectrum_bin(c, k2, "k2", why);
  std::ostringstream description;
  description << "generic B(k1,k2,theta) with k1 = " << number(k1) << ", k2 = " << number(k2) << " h/Mpc";
  if (bin1 >= 0 && bin2 >= 0) {
    description << " (bins " << bin1 << " [" << number(c.k_lo[bin1]) << ", " << number(c.k_hi[bin1])
                << ") and " << bin2 << " [" << number(c.k_lo[bin2]) << ", " << number(c.k_hi[bin2])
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
    // docs/conventions.md: Triangles: θ between the vectors of the two legs, with q1 + q2 + q3 = 0 (θ → π
    // squeezed).
    const double cosine = std::clamp((q3 * q3 - q1 * q1 - q2 * q2) / (2 * q1 * q2), -1.0, 1.0);
    by_angle.emplace_back(std::acos(cosine), r);
  }
  std::sort(by_angle.begin(), by_angle.end());
  for (const auto& [theta, r] : by_angle) {
    set.rows.push_back(r);
    set.theta.push_back(theta);
  }
  if (set.rows.empty())
    set.why_empty = "no triangle row holds both bins";
  else
    set.theta_range =
        theta_range(c, 0.5 * (c.k_lo[bin1] + c.k_hi[bin1]), 0.5 * (c.k_lo[bin2] + c.k_hi[bin2]), set.theta);
  return set;
}

std::vector<std::pair<double, double>> paper_generic_pairs() { return {{0.094, 0.141}, {0.14, 0.15}}; }

std::vector<ShapeSet> shape_sets(const ShapeSetSource& c,
                                 const std::vector<std::pair<double, double>>& generic) {
  std::vector<ShapeSet> sets = {equilateral_set(c), isosceles_set(c), squeezed_set(c)};
  for (std::size_t g = 0; g < generic.size(); ++g)
    sets.push_back(generic_set(c, generic[g].first, generic[g].second, "generic" + std::to_string(g + 1)));
  return sets;
}

std::string without_hdf5_extension(const std::string& path) {
  std::string stem = path;
  for (const std::string extension : {".h5", ".hdf5"})
    if (stem.size() > extension.size() &&
        stem.compare(stem.size() - extension.size(), extension.size(), extension) == 0) {
      stem.resize(stem.size() - extension.size());
      break;
    }
  return stem;
}

std::string shape_set_path(const std::string& output, const std::string& name) {
  return without_hdf5_extension(output) + "." + name + ".txt";
}

std::vector<std::string> shape_set_paths(const std::string& output,
                                         const std::vector<std::pair<double, double>>& generic) {
  std::vector<std::string> paths;
  for (const char* name : {"equilateral", "isosceles", "squeezed"})
    paths.push_back(shape_set_path(output, name));
  for (std::size_t g = 0; g < generic.size(); ++g)
    paths.push_back(shape_set_path(output, "generic" + std::to_string(g + 1)));
  return paths;
}

}  // namespace bispec
