#pragma once
// Tables of named columns (estimate/columns.hpp) as 1-D datasets of an HDF5 group, shared by the
// measurement (docs/conventions.md: Output file) and combined (docs/conventions.md: Realization
// suites) files: the triangle-row columns (i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri) of
// every `bispectrum` group, the power-spectrum rows, and whole tables.
#include <hdf5.h>

#include <string>
#include <type_traits>
#include <vector>

#include "bispec/estimate/columns.hpp"
#include "bispec/estimate/measurement.hpp"
#include "bispec/core/hdf5_handle.hpp"

namespace bispec {

// A 1-D dataset `name` in `group` holding `column`, stored as `file_type`.
template <class T>
void write_column(hid_t group, const std::string& name, const std::vector<T>& column, hid_t file_type,
                  const std::string& file) {
  h5::write_dataset(group, name, column.data(), {static_cast<hsize_t>(column.size())}, file_type, file);
}

// Every column of `table` as a dataset: int as 32-bit, int64 as 64-bit integers, double as 64-bit
// floats.
template <class Table>
void write_columns(hid_t group, const Table& table, const Columns<Table>& columns, const std::string& file) {
  for (const Column<Table>& c : columns)
    visit_column(table, c, [&](const auto& values) {
      using V = typename std::decay_t<decltype(values)>::value_type;
      const hid_t type = std::is_same_v<V, double> ? H5T_IEEE_F64LE
                         : std::is_same_v<V, int>  ? H5T_STD_I32LE
                                                   : H5T_STD_I64LE;
      write_column(group, c.name, values, type, file);
    });
}

// The dataset a column is read from: its name, or its former name in a file written before the
// rename (docs/conventions.md: Output file).
template <class Table>
std::string stored_name(hid_t group, const Column<Table>& column) {
  if (column.former && !h5::link_exists(group, column.name) && h5::link_exists(group, column.former))
    return column.former;
  return column.name;
}

// Reads every column of `columns` into `table`; throws Error naming `file` for a missing one that
// is not optional.
template <class Table>
void read_columns(hid_t group, Table& table, const Columns<Table>& columns, const std::string& file) {
  for (const Column<Table>& c : columns)
    if (!c.optional || h5::link_exists(group, c.name))
      visit_column(table, c, [&](auto& values) {
        using V = typename std::decay_t<decltype(values)>::value_type;
        values = h5::read_dataset_1d<V>(group, stored_name(group, c), file);
      });
}

void write_triangle_rows(hid_t group, const TriangleRows& rows, const std::string& file);
// Throws Error naming `file` for a missing column.
TriangleRows read_triangle_rows(hid_t group, const std::string& file);

}  // namespace bispec
