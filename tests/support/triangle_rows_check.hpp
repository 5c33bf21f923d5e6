#pragma once
// The triangle columns of two tables (measurements or combined files, docs/conventions.md: Output file and Realization suites) are identical.
#include <gtest/gtest.h>

#include <variant>

#include "bispec/estimate/columns.hpp"

namespace bispec::testing {

inline void expect_same_triangle_rows(const TriangleRows& x, const TriangleRows& y) {
  ASSERT_EQ(triangle_row_columns().size(), 11u);
  for (const Column<TriangleRows>& c : triangle_row_columns())
    std::visit(
        [&](auto member) { EXPECT_EQ(column_values(x, member, c.name), column_values(y, member, c.name)) << c.name; },
        c.member);
}

}  // namespace bispec::testing
