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

// The slab of `planes` planes from `start` of an n^3 mesh.
SlabLayout slab_of(std::ptrdiff_t n, std::ptrdiff_t start, std::ptrdiff_t planes) {
  SlabLayout l;
  l.n = n;
  l.local_n0 = planes;
  l.local_0_start = start;
  l.alloc_complex = planes * n * (n / 2 + 1);
  return l;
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

// The y-slab of `planes` y values from `start`, every x of each (the layout PrunedShellFft leaves
// with several ranks), or with one rank the whole mesh in x-slabs.
void check_sums(std::ptrdiff_t n, std::ptrdiff_t start, std::ptrdiff_t planes, PencilLayout::Kind kind) {
  const SlabLayout l = slab_of(n, start, planes);
  const PencilLayout rows = kind == PencilLayout::Kind::XSlabs ? PencilLayout::x_slabs(l) : PencilLayout::y_slabs(l);
  const CellFolding folding(rows);
  for (const bool asymmetric : {false, true}) {
    std::vector<double> field(static_cast<std::size_t>(l.local_n0 * n * l.nz_padded()),
                              1e30);  // padding never read
    double full = 0;
    for (std::ptrdiff_t r = 0; r < l.local_n0 * n; ++r)
      for (std::ptrdiff_t z = 0; z < n; ++z) {
        const auto [x, y] = rows.pencil_of_row(r);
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
    EXPECT_EQ(cells, static_cast<double>(n * n) * static_cast<double>(planes)) << "n " << n;
    if (asymmetric)
      EXPECT_GT(std::abs(sum - full), 1e-3 * std::abs(full))
          << "n " << n << ": the check must see an asymmetric part";
    else
      EXPECT_NEAR(sum, full, 1e-10 * std::abs(full)) << "n " << n;
  }
}

TEST(CellFolding, SymmetricFieldsSumAsOverTheWholeMesh) {
  using K = PencilLayout::Kind;
  check_sums(8, 0, 8, K::XSlabs);  // one rank: every row
  check_sums(8, 0, 8, K::YSlabs);
  check_sums(9, 0, 9, K::XSlabs);  // odd: no Nyquist plane
  check_sums(12, 5, 3, K::YSlabs);  // one rank's y-slab of several
  check_sums(2, 1, 1, K::YSlabs);
}

TEST(CellFolding, KeepsAboutAnEighthOfTheCells) {
  const CellFolding folding(PencilLayout::y_slabs(slab_of(64, 3, 2)));
  EXPECT_EQ(folding.size(), 2u * 33 * 34 / 2);  // 0 <= z <= x <= 32 on each of the 2 planes
  EXPECT_EQ(folding.segments().size(), 4u);     // orbits of 1, 2, 4 and 8 cells
}

TEST(CellFolding, RefusesRowsThatAreNotWholeXRanges) {
  // An x-slab of 4 planes with every y, as FFTW-MPI's slab layout holds them with two ranks.
  EXPECT_THROW(CellFolding(PencilLayout::x_slabs(slab_of(8, 4, 4))), Error);
  EXPECT_NO_THROW(CellFolding(PencilLayout::y_slabs(slab_of(8, 4, 4))));
}

}  // namespace
}  // namespace bispec
