// Pairing the members of a realization suite by seed and checking that they are comparable
// (docs/conventions.md: Realization suites: binning, grids, boxes, redshifts).
#include "bispec/combine/suite_pairing.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"

namespace bispec {

namespace {

using Member = SuiteMemberFile;

std::string format_number(double value) { return short_number(value, 12); }

bool close(double a, double b, double floor = 0) { return same_setup_value(a, b, floor); }

int any_member(const PairedRealization& r) {
  return r.gaussian >= 0 ? r.gaussian : r.plus >= 0 ? r.plus : r.minus;
}

void check_labels(const std::vector<Member>& members, const std::vector<int>& by_path) {
  for (const int m : by_path) {
    const auto& [path, measurement] = members[m];
    if (!measurement.inputs.empty())
      throw Error(path, "holds the cross-spectra of several inputs; combine takes measurements of one input");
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

// The template of the ±f members, which must all have the same (docs/conventions.md: Realization suites).
PrimordialTemplate suite_template(const std::vector<Member>& members, const std::vector<int>& by_path) {
  const Member* first = nullptr;
  for (const int m : by_path) {
    const Measurement& measurement = members[m].second;
    if (*measurement.fnl == 0) continue;
    if (!first) {
      first = &members[m];
    } else if (measurement.fnl_template != first->second.fnl_template) {
      throw Error(members[m].first, std::string("fnl_template = ") + to_string(measurement.fnl_template) +
                                        ", but " + first->first + " has " +
                                        to_string(first->second.fnl_template) +
                                        "; a suite's fNL members share one template");
    }
  }
  return first->second.fnl_template;
}

std::vector<PairedRealization> pair_by_seed(const std::vector<Member>& members,
                                            const std::vector<int>& by_path, double f) {
  std::map<long long, PairedRealization> by_seed;
  for (const int m : by_path) {
    const Measurement& measurement = members[m].second;
    const double fnl = *measurement.fnl;
    PairedRealization& r = by_seed[*measurement.seed];
    r.seed = *measurement.seed;
    int& slot = fnl == 0 ? r.gaussian : fnl > 0 ? r.plus : r.minus;
    if (slot >= 0)
      throw Error(members[m].first, "seed " + std::to_string(r.seed) + " with fnl = " + format_number(fnl) +
                                        " is also in " + members[slot].first);
    slot = m;
  }
  std::vector<PairedRealization> realizations;
  const PairedRealization* with_minus = nullptr;
  for (const auto& [seed, r] : by_seed) {
    realizations.push_back(r);
    if (r.minus >= 0 && !with_minus) with_minus = &r;
  }
  for (const PairedRealization& r : realizations) {
    const std::string& file = members[any_member(r)].first;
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

// A Gaussian-only set: each member is a realization of its own, ordered by seed where every member
// has one and by file name otherwise; two members with one seed are the same realization twice.
std::vector<PairedRealization> gaussian_realizations(const std::vector<Member>& members,
                                                     const std::vector<int>& by_path) {
  std::map<long long, int> by_seed;
  std::vector<PairedRealization> realizations;
  for (const int m : by_path) {
    const Measurement& measurement = members[m].second;
    if (measurement.fnl && !std::isfinite(*measurement.fnl))
      throw Error(members[m].first, "fnl is not a finite number");
    PairedRealization r;
    r.gaussian = m;
    r.has_seed = measurement.seed.has_value();
    if (r.has_seed) {
      r.seed = *measurement.seed;
      const auto [slot, added] = by_seed.emplace(r.seed, m);
      if (!added)
        throw Error(members[m].first, "seed " + std::to_string(r.seed) + " is also in " +
                                          members[slot->second].first + " (the same realization twice)");
    }
    realizations.push_back(r);
  }
  if (by_seed.size() == realizations.size())
    std::stable_sort(realizations.begin(), realizations.end(),
                     [](const PairedRealization& a, const PairedRealization& b) { return a.seed < b.seed; });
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

// Everything that makes two members comparable row by row (docs/conventions.md: Realization suites: binning,
// grids, boxes, redshifts).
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
  const BispectrumTable& b = m.bispectrum();
  const BispectrumTable& rb = ref.bispectrum();
  if (b.size() != rb.size())
    differs("the number of triangle rows", std::to_string(b.size()), std::to_string(rb.size()));
  if (!same_column(b.i1, rb.i1) || !same_column(b.i2, rb.i2) || !same_column(b.i3, rb.i3))
    throw Error(file, "triangle rows (i1 i2 i3) differ from those" + in_ref);
  if (m.power().size() != ref.power().size())
    differs("the number of P bins", std::to_string(m.power().size()), std::to_string(ref.power().size()));
  if (!same_doubles(m.power().k_lo, ref.power().k_lo) || !same_doubles(m.power().k_hi, ref.power().k_hi))
    throw Error(file, "P bins (k_lo, k_hi) differ from those" + in_ref);
}

}  // namespace

bool same_setup_value(double a, double b, double floor) {
  return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), floor});
}

PairedSuite pair_suite_members(const std::vector<Member>& members, GaussianOnlySets gaussian_only) {
  if (members.empty()) throw Error("suite", "no member files given");
  // Checks run in file-name order, so that the file an error names does not depend on argument order.
  std::vector<int> by_path(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) by_path[i] = static_cast<int>(i);
  std::stable_sort(by_path.begin(), by_path.end(),
                   [&](int a, int b) { return members[a].first < members[b].first; });
  for (const int m : by_path)
    if (!members[m].second.bispectrum_measured)
      throw Error(members[m].first, "holds power spectra only (measured with --no-bispectrum); a suite's members "
                                    "need their bispectrum");
  PairedSuite suite;
  suite.has_ng = std::any_of(by_path.begin(), by_path.end(), [&](int m) {
    const std::optional<double>& fnl = members[m].second.fnl;
    return fnl && *fnl != 0;
  });
  if (!suite.has_ng && gaussian_only == GaussianOnlySets::accepted) {
    suite.realizations = gaussian_realizations(members, by_path);
  } else {
    check_labels(members, by_path);
    suite.fnl = suite_fnl(members, by_path);
    suite.fnl_template = suite_template(members, by_path);
    suite.realizations = pair_by_seed(members, by_path, suite.fnl);
  }
  const Member& reference = members[suite.realizations.front().gaussian];
  for (const PairedRealization& r : suite.realizations)
    for (const int m : {r.gaussian, r.plus, r.minus})
      if (m >= 0) check_compatible(members[m], reference);
  suite.has_minus = suite.realizations.front().minus >= 0;
  return suite;
}

}  // namespace bispec
