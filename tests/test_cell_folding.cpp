// CellFolding (triangles/cell_folding.hpp): the folded cells with their orbit sizes stand for every
// cell exactly once, so a field symmetric under x -> -x, z -> -z and x <-> z sums to the same as
// over the whole mesh; rows that are not whole x ranges are refused.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/triangles/cell_folding.hpp"

namespace bispec {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Rows (x, y) for the y values ys, every x of each (the layout PrunedShellFft leaves).
struct Rows {
  SlabLayout layout;
  std::vector<std::ptrdiff_t> ys;
  std::array<std::ptrdiff_t, 2> operator()(std::ptrdiff_t r) const {
    return {r % layout.n, ys[static_cast<std::size_t>(r / layout.n)]};
  }
};

Rows rows_for(std::ptrdiff_t n, std::vector<std::ptrdiff_t> ys) {
  Rows rows;
  rows.layout.n = n;
  rows.layout.local_n0 = static_cast<std::ptrdiff_t>(ys.size());
  rows.layout.alloc_complex = rows.layout.local_n0 * n * (n / 2 + 1);
  rows.ys = std::move(ys);
  return rows;
}

// A field with the folding's symmetry (and none in y), plus a part without it when `asymmetric`.
double value(std::ptrdiff_t x, std::ptrdiff_t y, std::ptrdiff_t z, std::ptrdiff_t n, bool asymmetric) {
  const double u = kTwoPi * static_cast<double>(x) / static_cast<double>(n);
  const double w = kTwoPi * static_cast<double>(z) / static_cast<double>(n);
  const double v = 0.3 + static_cast<double>(y);
  const double cu = std::cos(u), cw = std::cos(w);
  double f = 2 + v * cu * cw + cu * cu + cw * cw + v * v * std::cos(3 * u) * std::cos(3 * w);
  if (asymmetric) f += std::sin(u) + 0.1 * static_cast<double>(x);
  return f;
}

void check_sums(std::ptrdiff_t n, const std::vector<std::ptrdiff_t>& ys) {
  const Rows rows = rows_for(n, ys);
  const SlabLayout& l = rows.layout;
  const CellFolding folding(l, rows);
  for (const bool asymmetric : {false, true}) {
    std::vector<double> field(static_cast<std::size_t>(l.local_n0 * n * l.nz_padded()),
                              1e30);  // padding never read
    double full = 0;
    for (std::ptrdiff_t r = 0; r < l.local_n0 * n; ++r)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        const auto [x, y] = rows(r);
        field[static_cast<std::size_t>(r * l.nz_padded() + z)] = value(x, y, z, n, asymmetric);
        full += value(x, y, z, n, asymmetric);
      }
    std::vector<double> folded(folding.size());
    folding.gather(field.data(), folded.data());
    double sum = 0, cells = 0;
    for (const CellFolding::Segment& s : folding.segments()) {
      for (std::size_t c = s.begin; c < s.begin + s.length; ++c) sum += s.weight * folded[c];
      cells += s.weight * static_cast<double>(s.length);
    }
    EXPECT_EQ(cells, static_cast<double>(n * n) * static_cast<double>(ys.size())) << "n " << n;
    if (asymmetric)
      EXPECT_GT(std::abs(sum - full), 1e-3 * std::abs(full))
          << "n " << n << ": the check must see an asymmetric part";
    else
      EXPECT_NEAR(sum, full, 1e-10 * std::abs(full)) << "n " << n;
  }
}

TEST(CellFolding, SymmetricFieldsSumAsOverTheWholeMesh) {
  check_sums(8, {0, 1, 2, 3, 4, 5, 6, 7});     // one rank: every row
  check_sums(9, {0, 1, 2, 3, 4, 5, 6, 7, 8});  // odd: no Nyquist plane
  check_sums(12, {5, 6, 7});                   // one rank's y-slab of several
  check_sums(2, {1});
}

TEST(CellFolding, KeepsAboutAnEighthOfTheCells) {
  const Rows rows = rows_for(64, {3, 4});
  const CellFolding folding(rows.layout, rows);
  EXPECT_EQ(folding.size(), 2u * 33 * 34 / 2);  // 0 <= z <= x <= 32 on each of the 2 planes
  EXPECT_EQ(folding.segments().size(), 4u);     // orbits of 1, 2, 4 and 8 cells
}

TEST(CellFolding, RefusesRowsThatAreNotWholeXRanges) {
  SlabLayout l;
  l.n = 8;
  l.local_n0 = 4;  // an x-slab of 4 planes with every y, as FFTW-MPI's slab layout holds them
  const auto slab = [](std::ptrdiff_t r) { return std::array<std::ptrdiff_t, 2>{r / 8, r % 8}; };
  EXPECT_THROW(CellFolding(l, slab), Error);
}

}  // namespace
}  // namespace bispec
