// Pairing the members of a realization suite and averaging the per-realization combinations
// (docs/conventions.md: Realization suites, paper §4: ratio, difference and even part are formed within each
// realization, then averaged, so that the shared seed cancels most of the sampling variance).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "bispec/combine/combined.hpp"
#include "bispec/combine/suite_pairing.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/estimate/columns.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

using Member = SuiteMemberFile;
using Realization = PairedRealization;

// One per-realization quantity, row by row: f(B_0, B_+, B_−) with B_− = NaN when absent.
using Combination = std::function<double(double g, double plus, double minus)>;

MeanAndError average(const std::vector<Member>& members, const std::vector<Realization>& realizations,
                     const std::function<const std::vector<double>&(const Measurement&)>& column,
                     const Combination& combine) {
  std::vector<std::vector<double>> values;
  for (const Realization& r : realizations) {
    const std::vector<double>& g = column(members[r.gaussian].second);
    const std::vector<double>& plus =
        column(members[r.plus >= 0 ? r.plus : r.gaussian].second);  // Gaussian only: unused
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

// A member's one spectrum of each kind (combine takes measurements of one input).
const PowerSpectrumTable& one_input_power(const Measurement& m) { return m.power(); }
const BispectrumTable& one_input_bispectrum(const Measurement& m) { return m.bispectrum(); }

// The optional (multipole) columns of `columns` that the members have, combined as B is; a column
// that some members have and others lack, or lines of sight that differ, are refused.
template <class Table>
std::vector<CombinedColumn> combine_multipoles(const std::vector<Member>& members, const PairedSuite& suite,
                                               const Columns<Table>& columns, const Table& (*table)(const Measurement&),
                                               const char* group) {
  std::vector<int> used;  // the members in the suite, in its order
  for (const Realization& r : suite.realizations)
    for (const int m : {r.gaussian, r.plus, r.minus})
      if (m >= 0) used.push_back(m);
  const Member& ref = members[static_cast<std::size_t>(used.front())];
  std::vector<CombinedColumn> out;
  for (const Column<Table>& c : columns) {
    if (!c.optional || !c.combined) continue;
    const auto column = [&](const Measurement& m) -> const std::vector<double>& { return double_column(table(m), c); };
    for (const int m : used) {
      const Member& other = members[static_cast<std::size_t>(m)];
      if (column(other.second).empty() != column(ref.second).empty()) {
        const Member& lacking = column(other.second).empty() ? other : ref;
        const Member& having = column(other.second).empty() ? ref : other;
        throw Error(lacking.first, std::string(group) + " has no column " + c.name + ", which " +
                                       having.first +
                                       " has (every member must be measured with the same --multipoles)");
      }
    }
    if (column(ref.second).empty()) continue;
    CombinedColumn combined;
    combined.name = c.name;
    combined.G = average(members, suite.realizations, column, kGaussian);
    if (suite.has_ng) {
      combined.NG = average(members, suite.realizations, column, kPlus);
      combined.diff = average(members, suite.realizations, column, kDifference);
    }
    if (suite.has_minus) combined.even = average(members, suite.realizations, column, kEven);
    out.push_back(std::move(combined));
  }
  return out;
}

}  // namespace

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

CombinedMeasurement combine_members(const std::vector<Member>& members) {
  if (members.empty()) throw Error("combine", "no member files given");
  const PairedSuite suite = pair_suite_members(members, GaussianOnlySets::accepted);
  const std::vector<Realization>& realizations = suite.realizations;
  const double f = suite.fnl;

  CombinedMeasurement c;
  const Member& reference = members[realizations.front().gaussian];
  for (const Realization& r : realizations)
    for (const int m : {r.gaussian, r.plus, r.minus})
      if (m >= 0) c.inputs.push_back(members[m].first);

  const Measurement& ref = reference.second;
  c.n_realizations = static_cast<int>(realizations.size());
  c.fnl = f;
  c.fnl_template = suite.fnl_template;
  c.redshift = ref.redshift;
  c.provenance = ref.provenance;
  for (const Realization& r : realizations)
    if (r.has_seed) c.seeds.push_back(r.seed);
  if (c.seeds.size() != realizations.size()) c.seeds.clear();  // some members carry none
  c.has_ng = suite.has_ng;
  c.has_minus = suite.has_minus;
  c.box_size = ref.box_size;
  c.ngrid = ref.ngrid;
  c.n_particles = ref.n_particles;
  for (const std::string& input : c.inputs) {
    const auto member =
        std::find_if(members.begin(), members.end(), [&](const Member& m) { return m.first == input; });
    if (member->second.n_particles != ref.n_particles) c.n_particles = 0;
    if (member->second.provenance.made_by != ref.provenance.made_by) c.provenance = {"mixed", {}};
    if (member->second.los != ref.los)
      throw Error(input, "has line of sight '" + member->second.los + "', " + reference.first + " has '" +
                             ref.los +
                             "' (the multipoles of one suite are measured about one line of sight)");
  }
  c.dk = ref.dk;
  c.kmin = ref.kmin;
  c.kmax = ref.kmax;
  c.mas = ref.mas;
  c.interlacing = ref.interlacing;
  c.version = version_string;
  c.los = ref.los;

  // Counts and effective triangles depend only on grid and binning (docs/conventions.md: Estimators): the
  // reference's.
  const BispectrumTable& rb = ref.bispectrum();
  CombinedBispectrum& b = c.bispectrum;
  static_cast<TriangleRows&>(b) = rb;
  const auto B = [](const Measurement& m) -> const std::vector<double>& { return m.bispectrum().B; };
  const auto Q = [](const Measurement& m) -> const std::vector<double>& { return m.bispectrum().Q; };
  if (b.size() > 0) {
    b.B_G = average(members, realizations, B, kGaussian);
    b.Q_G = average(members, realizations, Q, kGaussian);
    if (c.has_ng) {
      b.B_NG = average(members, realizations, B, kPlus);
      b.ratio = average(members, realizations, B, kRatio);
      b.diff = average(members, realizations, B, kDifference);
    }
    if (c.has_minus) b.even = average(members, realizations, B, kEven);
    // docs/conventions.md: Redshift space: the multipoles combined as B is.
    b.multipoles =
        combine_multipoles(members, suite, bispectrum_columns(), &one_input_bispectrum, "bispectrum");
  }

  const PowerSpectrumTable& rp = ref.power();
  CombinedPower& p = c.power;
  static_cast<PowerRows&>(p) = rp;
  const auto P = [](const Measurement& m) -> const std::vector<double>& { return m.power().P; };
  if (p.size() > 0) {
    p.P_G = average(members, realizations, P, kGaussian);
    if (c.has_ng) {
      p.P_NG = average(members, realizations, P, kPlus);
      p.ratio = average(members, realizations, P, kRatio);
      p.diff = average(members, realizations, P, kDifference);
    }
    if (c.has_minus) p.even = average(members, realizations, P, kEven);
    p.multipoles = combine_multipoles(members, suite, power_columns(), &one_input_power, "power");
  }
  return c;
}

}  // namespace bispec
