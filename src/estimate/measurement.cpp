#include "bispec/estimate/measurement.hpp"

#include <algorithm>

namespace bispec {

namespace {

template <class Table>
Table& find_or_add(std::deque<Spectrum<Table>>& spectra, const SpectrumKey& key) {
  const auto found =
      std::find_if(spectra.begin(), spectra.end(), [&](const Spectrum<Table>& s) { return s.key == key; });
  if (found != spectra.end()) return found->table;
  spectra.push_back({key, Table{}});
  return spectra.back().table;
}

template <class Table>
const Table& find_or_empty(const std::deque<Spectrum<Table>>& spectra, const SpectrumKey& key) {
  static const Table empty;
  const auto found =
      std::find_if(spectra.begin(), spectra.end(), [&](const Spectrum<Table>& s) { return s.key == key; });
  return found != spectra.end() ? found->table : empty;
}

}  // namespace

PowerSpectrumTable& Measurement::power(const SpectrumKey& key) { return find_or_add(power_spectra, key); }
BispectrumTable& Measurement::bispectrum(const SpectrumKey& key) { return find_or_add(bispectra, key); }
const PowerSpectrumTable& Measurement::power(const SpectrumKey& key) const {
  return find_or_empty(power_spectra, key);
}
const BispectrumTable& Measurement::bispectrum(const SpectrumKey& key) const { return find_or_empty(bispectra, key); }

std::string spectrum_group(const Measurement& m, const SpectrumKey& key, const std::string& kind) {
  if (m.several_inputs()) return kind + "_" + key.letters;
  return key.axis.empty() ? kind : kind + "_los_" + key.axis;
}

std::string combination_letters(const Measurement& m) {
  std::string list;
  for (const auto& b : m.bispectra) list += (list.empty() ? "" : ",") + b.key.letters;
  return list;
}

}  // namespace bispec
