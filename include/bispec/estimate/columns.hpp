#pragma once
// The columns of the output tables (docs/conventions.md: Output file and Realization suites), described once:
// a name, the member that holds it, and whether it is optional (the multipoles, made from the list of
// orders in multipole_orders.hpp: empty when not measured, and then neither written, read nor printed). The HDF5 writer and reader, the text tables, the row checks and
// `combine` all walk these lists, so a column is added in one place.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "bispec/estimate/measurement.hpp"

namespace bispec {

// The member a column is kept in: a vector of its own, or the column of its name in a NamedColumns
// (the multipoles).
template <class Table>
using ColumnMember = std::variant<std::vector<int> Table::*, std::vector<std::int64_t> Table::*,
                                  std::vector<double> Table::*, NamedColumns Table::*>;

template <class Table>
struct Column {
  std::string name;
  ColumnMember<Table> member;
  bool optional = false;
  // Averaged over realizations by `combine` (an optional column); the Gaussian variances of the
  // multipoles are a measurement's own and are not.
  bool combined = true;
  // The name the column had in files of earlier versions (docs/conventions.md: Output file, renamed
  // columns), read when `name` is absent; null if it never had another.
  const char* former = nullptr;
};
template <class Table>
using Columns = std::vector<Column<Table>>;

// i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri: what identifies a triangle row.
const Columns<TriangleRows>& triangle_row_columns();
// The triangle rows, then B B_shot Q P_k1 P_k2 P_k3 var_gauss, then the optional multipoles of each
// order of kMultipoleOrders, B0_1 B0_1_shot B0_1_var_gauss B2_1 ... B4_3 B4_3_shot B4_3_var_gauss ...
// (docs/conventions.md: Redshift space).
const Columns<BispectrumTable>& bispectrum_columns();
// k_lo k_hi k_center k_eff n_modes: what identifies a power-spectrum row.
const Columns<PowerRows>& power_row_columns();
// k_lo k_hi k_center k_eff P n_modes, then the optional multipoles P0 P2 P4 ... of kMultipoleOrders
// and their variances P0_var_gauss P2_var_gauss P4_var_gauss ...
const Columns<PowerSpectrumTable>& power_columns();

// The values of column `name` held in `member`: the vector itself, or the named column (created
// empty in a table being filled, an empty one when absent from a table being read).
template <class Table, class E>
std::vector<E>& column_values(Table& table, std::vector<E> Table::*member, const std::string&) {
  return table.*member;
}
template <class Table, class E>
const std::vector<E>& column_values(const Table& table, std::vector<E> Table::*member, const std::string&) {
  return table.*member;
}
template <class Table>
std::vector<double>& column_values(Table& table, NamedColumns Table::*member, const std::string& name) {
  return (table.*member)[name];
}
template <class Table>
const std::vector<double>& column_values(const Table& table, NamedColumns Table::*member, const std::string& name) {
  return named_column(table.*member, name);
}

// visit(values) with the vector that holds column c of `table` (const or not, as `table` is).
template <class Table, class Visit>
decltype(auto) visit_column(Table& table, const Column<std::remove_const_t<Table>>& c, Visit&& visit) {
  return std::visit([&](auto member) -> decltype(auto) { return visit(column_values(table, member, c.name)); },
                    c.member);
}

// A column of doubles of `table` (every optional column is one).
template <class Table>
const std::vector<double>& double_column(const Table& table, const Column<Table>& c) {
  return visit_column(table, c, [](const auto& values) -> const std::vector<double>& {
    if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<double>>)
      return values;
    else
      throw std::logic_error("column is not of doubles");
  });
}

// A member of a base table as a member of a table derived from it.
template <class Derived, class Base, class E>
std::vector<E> Derived::*member_of_derived(std::vector<E> Base::*member) {
  return member;
}
template <class Derived, class Base>
NamedColumns Derived::*member_of_derived(NamedColumns Base::*member) {
  return member;
}

// A base table's columns as columns of a table derived from it.
template <class Derived, class Base>
Columns<Derived> columns_of_base(const Columns<Base>& base) {
  Columns<Derived> out;
  for (const Column<Base>& c : base)
    std::visit(
        [&](auto member) { out.push_back({c.name, member_of_derived<Derived>(member), c.optional, c.combined, c.former}); },
               c.member);
  return out;
}

// The rows a column holds.
template <class Table>
std::size_t column_rows(const Table& table, const Column<Table>& column) {
  return visit_column(table, column, [](const auto& values) { return values.size(); });
}

// The columns that `table` has: all but the empty optional ones.
template <class Table>
Columns<Table> present_columns(const Table& table, const Columns<Table>& columns) {
  Columns<Table> out;
  for (const Column<Table>& c : columns)
    if (!c.optional || column_rows(table, c) > 0) out.push_back(c);
  return out;
}

// The names, space-separated ("i1 i2 ..."), for text headers.
template <class Table>
std::string column_names(const Columns<Table>& columns) {
  std::string names;
  for (const Column<Table>& c : columns) names += (names.empty() ? "" : " ") + c.name;
  return names;
}

}  // namespace bispec
