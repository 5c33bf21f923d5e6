#include "bispec/estimate/line_of_sight_mean.hpp"

#include <algorithm>
#include <string>
#include <type_traits>

#include "bispec/core/error.hpp"
#include "bispec/core/named_choice.hpp"
#include "bispec/estimate/columns.hpp"

namespace bispec {

namespace {

template <class Rows>
bool is_row_column(const std::string& name, const Columns<Rows>& rows) {
  return std::any_of(rows.begin(), rows.end(), [&](const Column<Rows>& c) { return name == c.name; });
}

// tables[0] with every double column that is not a row column replaced by the mean over `tables`.
template <class Table, class Rows>
Table mean_table(const std::vector<const Table*>& tables, const Columns<Table>& columns,
                 const Columns<Rows>& rows, const std::string& group) {
  Table mean = *tables.front();
  for (const Column<Table>& c : present_columns(mean, columns)) {
    if (is_row_column(c.name, rows)) continue;  // the integers are all row columns
    visit_column(mean, c, [&](auto& values) {
      if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<double>>) {
        for (const Table* t : tables)
          if (double_column(*t, c).size() != values.size())
            throw Error("--rsd-axis all", group + " column " + c.name + " differs in length between the axes");
        for (std::size_t i = 0; i < values.size(); ++i) {
          double sum = 0;
          for (const Table* t : tables) sum += double_column(*t, c)[i];
          values[i] = sum / static_cast<double>(tables.size());
        }
      }
    });
  }
  return mean;
}

}  // namespace

Measurement mean_over_lines_of_sight(const std::vector<Measurement>& runs) {
  if (runs.empty()) throw Error("--rsd-axis all", "no line of sight measured");
  std::vector<const PowerSpectrumTable*> power;
  std::vector<const BispectrumTable*> bispectrum;
  for (const Measurement& run : runs) {
    power.push_back(&run.power());
    bispectrum.push_back(&run.bispectrum());
    const BispectrumTable &b = *bispectrum.back(), &first = *bispectrum.front();
    if (power.back()->k_center != power.front()->k_center || b.i1 != first.i1 || b.i2 != first.i2 ||
        b.i3 != first.i3)
      throw Error("--rsd-axis all", "the axes' measurements have different rows");
  }
  Measurement m = runs.front();
  m.los = "all";
  m.power_spectra.clear();
  m.bispectra.clear();
  // docs/conventions.md: Redshift space: the mean over the lines of sight, column by column, then each
  // line of sight's own.
  m.power_spectra.push_back({{}, mean_table(power, power_columns(), power_row_columns(), "power")});
  if (m.bispectrum_measured)
    m.bispectra.push_back({{}, mean_table(bispectrum, bispectrum_columns(), triangle_row_columns(), "bispectrum")});
  for (std::size_t a = 0; a < runs.size(); ++a) {
    const SpectrumKey along("A", axis_name(static_cast<int>(a)));
    m.power_spectra.push_back({along, runs[a].power()});
    if (m.bispectrum_measured) m.bispectra.push_back({along, runs[a].bispectrum()});
    if (runs[a].shot_noise_exceeds_power > m.shot_noise_exceeds_power) {
      m.shot_noise_exceeds_power = runs[a].shot_noise_exceeds_power;
      m.shot_noise_warning = runs[a].shot_noise_warning;
    }
  }
  return m;
}

}  // namespace bispec
