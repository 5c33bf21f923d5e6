#pragma once
// The triangle-row columns (i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri) of a `bispectrum`
// group, shared by the measurement (docs/conventions.md: Output file) and combined (docs/conventions.md: Realization suites) files.
#include <hdf5.h>

#include <string>
#include <vector>

#include "bispec/estimate/measurement.hpp"
#include "bispec/io/hdf5_handle.hpp"

namespace bispec {

// A 1-D dataset `name` in `group` holding `column`, stored as `file_type`.
template <class T>
void write_column(hid_t group, const std::string& name, const std::vector<T>& column, hid_t file_type,
                  const std::string& file) {
  h5::write_dataset(group, name, column.data(), {static_cast<hsize_t>(column.size())}, file_type, file);
}

void write_triangle_rows(hid_t group, const TriangleRows& rows, const std::string& file);
// Throws Error naming `file` for a missing column.
TriangleRows read_triangle_rows(hid_t group, const std::string& file);

}  // namespace bispec
