#include "bispec/triangles/cell_folding.hpp"

#include <map>

#include "bispec/core/error.hpp"

namespace bispec {

double folded_field_bytes(const SlabLayout& slab) {
  const double half = static_cast<double>(slab.n / 2);
  return 8.0 * static_cast<double>(slab.local_n0) * (half + 1) * (half + 2) / 2;
}

namespace {
// Whether c represents its orbit {c, N - c} under c -> -c mod N: 0 <= c <= N/2.
bool is_folded(std::ptrdiff_t c, std::ptrdiff_t n) { return 2 * c <= n; }
// The orbit of c under c -> -c mod N: 1 for 0 and N/2, else 2.
int flips(std::ptrdiff_t c, std::ptrdiff_t n) { return c == 0 || 2 * c == n ? 1 : 2; }
}  // namespace

CellFolding::CellFolding(const PencilLayout& rows) : rows_(rows) {
  // The rows must hold every x of each of their y values, or an orbit would leave the rank.
  if (!rows.holds_whole_x_ranges())
    throw Error("cell folding", "a rank's rows are not whole x ranges of their y values (x-slabs of several ranks)");
  const std::ptrdiff_t n = rows.n(), nz_padded = 2 * (n / 2 + 1);
  std::map<int, std::vector<std::size_t>> by_orbit;  // orbit size -> offsets, in storage order
  for (std::ptrdiff_t r = 0; r < rows.rows(); ++r) {
    const std::ptrdiff_t x = rows.pencil_of_row(r)[0];
    if (!is_folded(x, n)) continue;
    for (std::ptrdiff_t z = 0; z <= x; ++z) {
      const int orbit = flips(x, n) * flips(z, n) * (x == z ? 1 : 2);
      by_orbit[orbit].push_back(static_cast<std::size_t>(r * nz_padded + z));
    }
  }
  for (const auto& [orbit, offsets] : by_orbit) {
    segments_.push_back({offsets_.size(), offsets.size(), static_cast<double>(orbit)});
    offsets_.insert(offsets_.end(), offsets.begin(), offsets.end());
  }
}

}  // namespace bispec
