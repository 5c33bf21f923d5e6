#pragma once
// Rows of a table of named columns (estimate/columns.hpp) as text: integers as integers, doubles
// with 11 significant digits, separated by single spaces.
#include <cinttypes>
#include <cstdio>
#include <variant>

#include "bispec/estimate/columns.hpp"

namespace bispec {

template <class Table>
void print_row(std::FILE* out, const Table& table, const Columns<Table>& columns, std::size_t row) {
  const char* separator = "";
  for (const Column<Table>& c : columns) {
    visit_column(table, c, [&](const auto& values) {
      const auto value = values[row];
      using V = std::decay_t<decltype(value)>;
      if constexpr (std::is_same_v<V, double>)
        std::fprintf(out, "%s%.10e", separator, value);
      else
        std::fprintf(out, "%s%" PRId64, separator, static_cast<std::int64_t>(value));
    });
    separator = " ";
  }
}

}  // namespace bispec
