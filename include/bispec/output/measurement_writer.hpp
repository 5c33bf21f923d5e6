#pragma once
// The result file of `bispec measure` (docs/conventions.md: Output file) in HDF5, its text twin, and reading it back.
#include <hdf5.h>

#include <string>
#include <vector>

#include "bispec/estimate/measurement.hpp"

namespace bispec {

// Root only. Refuses to replace an existing file unless `overwrite` (Error naming the file). Writes
// PATH.tmp.<pid> and renames it; nothing is left behind on failure. One input: groups `power` and
// `bispectrum`; several (m.inputs): power_XY and bispectrum_XYZ, and the inputs' root attributes.
void write_measurement_hdf5(const Measurement& m, const std::string& path, bool overwrite);

// The power-spectrum table that goes with the triangle table `text_path`: "OUT.txt" -> "OUT.power.txt",
// any other name gets ".power.txt" appended (docs/conventions.md: Output file).
std::string power_table_path(const std::string& text_path);

// The text tables write_measurement_text writes for `text_path`: `text_path` and its power table, or
// the power table alone when the bispectrum was not measured (docs/conventions.md: Power only).
std::vector<std::string> text_table_paths(const std::string& text_path, bool bispectrum_measured);

// Root only, same file rules for both files (neither is written if either exists without
// `overwrite`). One table per file, so that numpy.loadtxt and pandas.read_csv read each as it is:
// `path` holds the triangle rows under
//   # columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P_k1 P_k2 P_k3 var_gauss
// and power_table_path(path) the power-spectrum rows under
//   # columns: k_lo k_hi k_center k_eff P n_modes
// each after '#' lines with the attributes and options. With several inputs every bispectrum_XYZ
// table is in `path` and every power_XY table in the power file, each after a blank line and a
// '# NAME' line. Without the bispectrum only the power file is written. Columns: estimate/columns.hpp.
void write_measurement_text(const Measurement& m, const std::string& path, bool overwrite);

// Reads a file written by write_measurement_hdf5. Throws Error naming the file for anything missing.
Measurement read_measurement_hdf5(const std::string& path);

// Root attributes fields_made_by and fields_NAME of how the fields were made (core/provenance.hpp),
// written where known and read back (every fields_* attribute but fields_made_by is a number).
void write_provenance(hid_t object, const FieldProvenance& provenance, const std::string& path);
FieldProvenance read_provenance(hid_t object, const std::string& path);

}  // namespace bispec
