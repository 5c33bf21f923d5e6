#include "bispec/triangles/cell_folding.hpp"

#include <map>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {
// Whether c represents its orbit {c, N - c} under c -> -c mod N: 0 <= c <= N/2.
bool is_folded(std::ptrdiff_t c, std::ptrdiff_t n) { return 2 * c <= n; }
// The orbit of c under c -> -c mod N: 1 for 0 and N/2, else 2.
int flips(std::ptrdiff_t c, std::ptrdiff_t n) { return c == 0 || 2 * c == n ? 1 : 2; }
}  // namespace

CellFolding::CellFolding(const SlabLayout& layout,
                         const std::function<std::array<std::ptrdiff_t, 2>(std::ptrdiff_t)>& pencil_of_row) {
  const std::ptrdiff_t n = layout.n, rows = layout.local_n0 * layout.n;
  // The rows must hold every x of each of their y values, or an orbit would leave the rank.
  std::map<std::ptrdiff_t, std::vector<bool>> xs_of_y;
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const auto [x, y] = pencil_of_row(r);
    auto& xs = xs_of_y[y];
    xs.resize(static_cast<std::size_t>(n), false);
    if (x < 0 || x >= n || xs[static_cast<std::size_t>(x)])
      throw Error("cell folding", "a rank's rows are not whole x ranges of distinct y values");
    xs[static_cast<std::size_t>(x)] = true;
  }
  if (static_cast<std::ptrdiff_t>(xs_of_y.size()) * n != rows)
    throw Error("cell folding", "a rank's rows are not whole x ranges of distinct y values");

  std::map<int, std::vector<std::size_t>> by_orbit;  // orbit size -> offsets, in storage order
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const std::ptrdiff_t x = pencil_of_row(r)[0];
    if (!is_folded(x, n)) continue;
    for (std::ptrdiff_t z = 0; z <= x; ++z) {
      const int orbit = flips(x, n) * flips(z, n) * (x == z ? 1 : 2);
      by_orbit[orbit].push_back(static_cast<std::size_t>(r * layout.nz_padded() + z));
    }
  }
  for (const auto& [orbit, offsets] : by_orbit) {
    segments_.push_back({offsets_.size(), offsets.size(), static_cast<double>(orbit)});
    offsets_.insert(offsets_.end(), offsets.begin(), offsets.end());
  }
}

}  // namespace bispec
