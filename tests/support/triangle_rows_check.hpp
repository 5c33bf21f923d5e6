#pragma once
// The triangle columns of two tables (measurements or combined files, docs/conventions.md: Output file and Realization suites) are identical.
#include <gtest/gtest.h>

#include "bispec/estimate/measurement.hpp"

namespace bispec::testing {

inline void expect_same_triangle_rows(const TriangleRows& x, const TriangleRows& y) {
  EXPECT_EQ(x.i1, y.i1);
  EXPECT_EQ(x.i2, y.i2);
  EXPECT_EQ(x.i3, y.i3);
  EXPECT_EQ(x.k1, y.k1);
  EXPECT_EQ(x.k2, y.k2);
  EXPECT_EQ(x.k3, y.k3);
  EXPECT_EQ(x.k1_eff, y.k1_eff);
  EXPECT_EQ(x.k2_eff, y.k2_eff);
  EXPECT_EQ(x.k3_eff, y.k3_eff);
  EXPECT_EQ(x.cos12_eff, y.cos12_eff);
  EXPECT_EQ(x.ntri, y.ntri);
}

}  // namespace bispec::testing
