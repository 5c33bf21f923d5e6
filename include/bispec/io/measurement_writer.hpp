#pragma once
// The result file of `bispec measure` (docs/conventions.md: Output file) in HDF5, its text twin, and reading it back.
#include <string>

#include "bispec/estimate/measurement.hpp"

namespace bispec {

// Root only. Refuses to replace an existing file unless `overwrite` (Error naming the file). Writes
// PATH.tmp.<pid> and renames it; nothing is left behind on failure.
void write_measurement_hdf5(const Measurement& m, const std::string& path, bool overwrite);

// Root only, same file rules. One file, two tables: '#' lines with the attributes (and options),
// the bispectrum table under
//   # columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P1 P2 P3 var_gauss
// then a blank line and the power spectrum table under
//   # columns: k_lo k_hi k_center k_eff P n_modes
// Two tables in one file keep a measurement in one place; a reader splits at the second
// '# columns:' line (numpy.loadtxt with max_rows, or awk on the blank line).
void write_measurement_text(const Measurement& m, const std::string& path, bool overwrite);

// Reads a file written by write_measurement_hdf5. Throws Error naming the file for anything missing.
Measurement read_measurement_hdf5(const std::string& path);

}  // namespace bispec
