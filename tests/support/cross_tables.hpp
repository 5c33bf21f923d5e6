#pragma once
// The group of one combination in a measurement of several inputs (power_XY, bispectrum_XYZ), for
// the cross-spectra tests; a missing group is a test failure and an empty table.
#include <gtest/gtest.h>

#include <string>

#include "bispec/estimate/measurement.hpp"

namespace bispec::testing {

inline const BispectrumTable& table_of(const Measurement& m, const std::string& letters) {
  for (const auto& b : m.bispectra)
    if (b.key.letters == letters) return b.table;
  ADD_FAILURE() << "no bispectrum_" << letters;
  static const BispectrumTable none;
  return none;
}

inline const PowerSpectrumTable& power_of(const Measurement& m, const std::string& letters) {
  for (const auto& p : m.power_spectra)
    if (p.key.letters == letters) return p.table;
  ADD_FAILURE() << "no power_" << letters;
  static const PowerSpectrumTable none;
  return none;
}

}  // namespace bispec::testing
