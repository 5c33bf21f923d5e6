// Pairing the members of a realization suite and averaging the per-realization combinations
// (docs/conventions.md: Realization suites, paper §4: ratio, difference and even part are formed within each realization, then
// averaged, so that the shared seed cancels most of the sampling variance).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "bispec/combine/combined.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

using Member = std::pair<std::string, Measurement>;

std::string format_number(double value) { return short_number(value, 12); }

// Doubles written by the same binning code agree to round-off; anything else is a different setup.
bool close(double a, double b, double floor = 0) {
  return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), floor});
}

// The three members of one seed, as indices into the caller's vector (−1: absent).
struct Realization {
  long long seed = 0;
  int gaussian = -1, plus = -1, minus = -1;
  int any() const { return gaussian >= 0 ? gaussian : plus >= 0 ? plus : minus; }
};

void check_labels(const std::vector<Member>& members, const std::vector<int>& by_path) {
  for (const int m : by_path) {
    const auto& [path, measurement] = members[m];
    if (!measurement.fnl)
      throw Error(path, "has no fnl attribute; label the member with `bispec measure --fnl F --seed S`");
    if (!measurement.seed)
      throw Error(path, "has no seed attribute; label the member with `bispec measure --fnl F --seed S`");
    if (!std::isfinite(*measurement.fnl)) throw Error(path, "fnl is not a finite number");
  }
}

// The +f of the suite: the one nonzero |fNL|. When members disagree, the value most of them carry
// is taken as meant (ties: the first by file name), and the first file with another one is named.
double suite_fnl(const std::vector<Member>& members, const std::vector<int>& by_path) {
  std::vector<std::pair<int, int>> values;  // (first member with this |fNL|, how many carry it)
  for (const int m : by_path) {
    const double fnl = std::abs(*members[m].second.fnl);
    if (fnl == 0) continue;
    const auto same = std::find_if(values.begin(), values.end(), [&](const std::pair<int, int>& v) {
      return close(fnl, std::abs(*members[v.first].second.fnl));
    });
    if (same == values.end())
      values.emplace_back(m, 1);
    else
      ++same->second;
  }
  if (values.empty())
    throw Error(members[by_path.front()].first,
                "every member has fnl = 0; a suite needs fnl = +f members to pair with");
  const auto most = std::max_element(values.begin(), values.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  const double f = std::abs(*members[most->first].second.fnl);
  for (const int m : by_path) {
    const double fnl = *members[m].second.fnl;
    if (fnl != 0 && !close(std::abs(fnl), f))
      throw Error(members[m].first, "fnl = " + format_number(fnl) + ", but " + members[most->first].first +
                                        " and others have |fnl| = " + format_number(f) +
                                        "; a suite has fnl = 0, +f and optionally -f for one f");
  }
  return f;
}

std::vector<Realization> pair_by_seed(const std::vector<Member>& members, const std::vector<int>& by_path,
                                      double f) {
  std::map<long long, Realization> by_seed;
  for (const int m : by_path) {
    const Measurement& measurement = members[m].second;
    const double fnl = *measurement.fnl;
    Realization& r = by_seed[*measurement.seed];
    r.seed = *measurement.seed;
    int& slot = fnl == 0 ? r.gaussian : fnl > 0 ? r.plus : r.minus;
    if (slot >= 0)
      throw Error(members[m].first, "seed " + std::to_string(r.seed) + " with fnl = " + format_number(fnl) +
                                        " is also in " + members[slot].first);
    slot = m;
  }
  std::vector<Realization> realizations;
  const Realization* with_minus = nullptr;
  for (const auto& [seed, r] : by_seed) {
    realizations.push_back(r);
    if (r.minus >= 0 && !with_minus) with_minus = &r;
  }
  for (const Realization& r : realizations) {
    const std::string& file = members[r.any()].first;
    const std::string seed = "seed " + std::to_string(r.seed);
    if (r.gaussian < 0) throw Error(file, seed + " has no Gaussian member (fnl = 0)");
    if (r.plus < 0) throw Error(file, seed + " has no member with fnl = +" + format_number(f));
    if (with_minus && r.minus < 0)
      throw Error(file, seed + " has no member with fnl = -" + format_number(f) + ", but seed " +
                            std::to_string(with_minus->seed) + " has one (" +
                            members[with_minus->minus].first + "); give -f for every seed or none");
  }
  return realizations;
}

template <class T>
bool same_column(const std::vector<T>& a, const std::vector<T>& b) {
  return a == b;
}

bool same_doubles(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!close(a[i], b[i])) return false;
  return true;
}

// Everything that makes two members comparable row by row (docs/conventions.md: Realization suites: binning, grids, boxes, redshifts).
void check_compatible(const Member& member, const Member& reference) {
  const Measurement& m = member.second;
  const Measurement& ref = reference.second;
  const std::string& file = member.first;
  const std::string in_ref = " in " + reference.first;
  const auto differs = [&](const std::string& what, const std::string& value, const std::string& expected) {
    throw Error(file, what + " " + value + " differs from " + expected + in_ref);
  };
  if (m.ngrid != ref.ngrid) differs("ngrid", std::to_string(m.ngrid), std::to_string(ref.ngrid));
  if (!close(m.box_size, ref.box_size))
    differs("box_size", format_number(m.box_size), format_number(ref.box_size));
  // Snapshot headers write z = 1/a − 1, which need not be exactly 0 at a = 1.
  if (!close(m.redshift, ref.redshift, 1.0))
    differs("redshift", format_number(m.redshift), format_number(ref.redshift));
  if (!close(m.dk, ref.dk)) differs("dk", format_number(m.dk), format_number(ref.dk));
  if (!close(m.kmin, ref.kmin)) differs("kmin", format_number(m.kmin), format_number(ref.kmin));
  if (!close(m.kmax, ref.kmax)) differs("kmax", format_number(m.kmax), format_number(ref.kmax));
  if (m.mas != ref.mas) differs("mas", m.mas, ref.mas);
  if (m.interlacing != ref.interlacing)
    differs("interlacing", m.interlacing ? "on" : "off", ref.interlacing ? "on" : "off");
  const BispectrumTable& b = m.bispectrum;
  const BispectrumTable& rb = ref.bispectrum;
  if (b.size() != rb.size())
    differs("the number of triangle rows", std::to_string(b.size()), std::to_string(rb.size()));
  if (!same_column(b.i1, rb.i1) || !same_column(b.i2, rb.i2) || !same_column(b.i3, rb.i3))
    throw Error(file, "triangle rows (i1 i2 i3) differ from those" + in_ref);
  if (m.power.size() != ref.power.size())
    differs("the number of P bins", std::to_string(m.power.size()), std::to_string(ref.power.size()));
  if (!same_doubles(m.power.k_lo, ref.power.k_lo) || !same_doubles(m.power.k_hi, ref.power.k_hi))
    throw Error(file, "P bins (k_lo, k_hi) differ from those" + in_ref);
}

// values[r][row] → mean and error on the mean over r.
MeanAndError mean_and_error(const std::vector<std::vector<double>>& values) {
  MeanAndError out;
  const std::size_t n_real = values.size();
  const std::size_t rows = values.front().size();
  out.mean.assign(rows, 0.0);
  out.err.assign(rows, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t row = 0; row < rows; ++row) {
    double sum = 0;
    for (std::size_t r = 0; r < n_real; ++r) sum += values[r][row];
    const double mean = sum / static_cast<double>(n_real);
    out.mean[row] = mean;
    if (n_real < 2) continue;
    double squares = 0;  // two passes: the spread can be far below the mean (ratios near 1)
    for (std::size_t r = 0; r < n_real; ++r) squares += (values[r][row] - mean) * (values[r][row] - mean);
    out.err[row] = std::sqrt(squares / static_cast<double>(n_real - 1) / static_cast<double>(n_real));
  }
  return out;
}

// One per-realization quantity, row by row: f(B_0, B_+, B_−) with B_− = NaN when absent.
using Combination = std::function<double(double g, double plus, double minus)>;

MeanAndError average(const std::vector<Member>& members, const std::vector<Realization>& realizations,
                     const std::function<const std::vector<double>&(const Measurement&)>& column,
                     const Combination& combine) {
  std::vector<std::vector<double>> values;
  for (const Realization& r : realizations) {
    const std::vector<double>& g = column(members[r.gaussian].second);
    const std::vector<double>& plus = column(members[r.plus].second);
    const std::vector<double>* minus = r.minus >= 0 ? &column(members[r.minus].second) : nullptr;
    std::vector<double> row_values(g.size());
    for (std::size_t i = 0; i < g.size(); ++i)
      row_values[i] = combine(g[i], plus[i], minus ? (*minus)[i] : std::numeric_limits<double>::quiet_NaN());
    values.push_back(std::move(row_values));
  }
  return mean_and_error(values);
}

const Combination kGaussian = [](double g, double, double) { return g; };
const Combination kPlus = [](double, double plus, double) { return plus; };
const Combination kRatio = [](double g, double plus, double) { return plus / g; };
const Combination kDifference = [](double g, double plus, double) { return plus - g; };
const Combination kEven = [](double g, double plus, double minus) { return (plus + minus - 2 * g) / 2; };

}  // namespace

CombinedMeasurement combine_members(const std::vector<Member>& members) {
  if (members.empty()) throw Error("combine", "no member files given");
  // Checks run in file-name order, so that the file an error names does not depend on argument order.
  std::vector<int> by_path(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) by_path[i] = static_cast<int>(i);
  std::stable_sort(by_path.begin(), by_path.end(),
                   [&](int a, int b) { return members[a].first < members[b].first; });
  check_labels(members, by_path);
  const double f = suite_fnl(members, by_path);
  const std::vector<Realization> realizations = pair_by_seed(members, by_path, f);

  CombinedMeasurement c;
  const Member& reference = members[realizations.front().gaussian];
  for (const Realization& r : realizations)
    for (const int m : {r.gaussian, r.plus, r.minus})
      if (m >= 0) {
        check_compatible(members[m], reference);
        c.inputs.push_back(members[m].first);
      }

  const Measurement& ref = reference.second;
  c.n_realizations = static_cast<int>(realizations.size());
  c.fnl = f;
  c.redshift = ref.redshift;
  c.provenance = ref.provenance;
  for (const Realization& r : realizations) c.seeds.push_back(r.seed);
  c.has_minus = realizations.front().minus >= 0;
  c.box_size = ref.box_size;
  c.ngrid = ref.ngrid;
  c.dk = ref.dk;
  c.kmin = ref.kmin;
  c.kmax = ref.kmax;
  c.mas = ref.mas;
  c.interlacing = ref.interlacing;
  c.version = version_string;

  // Counts and effective triangles depend only on grid and binning (docs/conventions.md: Estimators): the reference's.
  const BispectrumTable& rb = ref.bispectrum;
  CombinedBispectrum& b = c.bispectrum;
  static_cast<TriangleRows&>(b) = rb;
  const auto B = [](const Measurement& m) -> const std::vector<double>& { return m.bispectrum.B; };
  const auto Q = [](const Measurement& m) -> const std::vector<double>& { return m.bispectrum.Q; };
  if (b.size() > 0) {
    b.B_G = average(members, realizations, B, kGaussian);
    b.B_NG = average(members, realizations, B, kPlus);
    b.Q_G = average(members, realizations, Q, kGaussian);
    b.ratio = average(members, realizations, B, kRatio);
    b.diff = average(members, realizations, B, kDifference);
    if (c.has_minus) b.even = average(members, realizations, B, kEven);
  }

  const PowerSpectrumTable& rp = ref.power;
  CombinedPower& p = c.power;
  p.k_lo = rp.k_lo, p.k_hi = rp.k_hi, p.k_center = rp.k_center, p.k_eff = rp.k_eff;
  p.n_modes = rp.n_modes;
  const auto P = [](const Measurement& m) -> const std::vector<double>& { return m.power.P; };
  if (p.size() > 0) {
    p.P_G = average(members, realizations, P, kGaussian);
    p.P_NG = average(members, realizations, P, kPlus);
    p.ratio = average(members, realizations, P, kRatio);
    p.diff = average(members, realizations, P, kDifference);
    if (c.has_minus) p.even = average(members, realizations, P, kEven);
  }
  return c;
}

}  // namespace bispec
