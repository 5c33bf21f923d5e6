#pragma once
// Sums of isotropic shell fields over a fraction of the mesh. The fields of the triangle
// counts and effective triangles (unit weights, |n|, 1/|n|, |n|^2 on each shell, docs/conventions.md: Triangles) depend on
// the modes through |n| only, and a shell's mode set is unchanged by n_x -> -n_x, n_z -> -n_z and
// n_x <-> n_z. Their real-space fields are therefore unchanged by x -> -x, z -> -z (mod N) and
// x <-> z, and so is any product of them: a sum over the mesh equals the sum over one cell of each
// orbit of that group of 8, each weighted by its orbit's size (1, 2, 4 or 8). Those cells are
// 0 <= z <= x <= N/2, about 1/8 of the mesh, which cuts the counts' memory and kernel work by 8.
// Only x and z are folded because every rank holds whole x-z planes (its rows cover every x for its
// own y values, as PrunedShellFft leaves them: PencilLayout::holds_whole_x_ranges), so no orbit
// crosses ranks. Only fields whose modes depend on |n| alone may be folded: Leg::isotropic, which
// ShellFieldCache checks.
#include <cstddef>
#include <vector>

#include "bispec/fft/pencil_layout.hpp"
#include "bispec/grid/slab_layout.hpp"

namespace bispec {

// Bytes of one folded double field of `slab` (CellFolding's cells: 0 <= z <= x <= N/2 of every
// local x-z plane).
double folded_field_bytes(const SlabLayout& slab);

class CellFolding {
 public:
  // The cells of one orbit's size, consecutive in the folded order.
  struct Segment {
    std::size_t begin = 0, length = 0;
    double weight = 0;  // the orbit size: the number of mesh cells each folded cell stands for
  };

  // For fields whose rows sit as `rows` says. Throws if they are not whole x ranges of their y values.
  explicit CellFolding(const PencilLayout& rows);

  // The layout of the fields this folding gathers from.
  const PencilLayout& rows() const { return rows_; }
  std::size_t size() const { return offsets_.size(); }
  const std::vector<Segment>& segments() const { return segments_; }

  // out[c] = field[offset of folded cell c], for the size() folded cells.
  template <class T>
  void gather(const T* field, T* out) const {
    for (std::size_t c = 0; c < offsets_.size(); ++c) out[c] = field[offsets_[c]];
  }

 private:
  PencilLayout rows_;
  std::vector<std::size_t> offsets_;  // into the padded real storage, ordered by orbit size
  std::vector<Segment> segments_;
};

}  // namespace bispec
