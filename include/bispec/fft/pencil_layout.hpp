#pragma once
// Which global (x, y) pencil each local row of a real-space field holds, as a type instead of a
// convention between the transform that leaves the field and the code that sums over it. A field's
// real storage is local_n0 * n rows of nz_padded() values (z = 0..n-1, then padding):
//   x-slabs (FFTW-MPI's slab layout, SlabFft's output, and PrunedShellFft's with one rank): row r
//     is (local_0_start + r / n, r % n), every y of this rank's x-planes;
//   y-slabs (PrunedShellFft's output with several ranks, docs/performance.md): row r is
//     (r / local_n0, local_0_start + r % local_n0), every x of as many y-planes as the x-slab has.
// Consumers that depend on the rows (cell folding needs whole x ranges; products of fields need
// one layout) take this type and check it.
#include <array>
#include <cstddef>

#include "bispec/grid/slab_layout.hpp"

namespace bispec {

class PencilLayout {
 public:
  enum class Kind { XSlabs, YSlabs };

  static PencilLayout x_slabs(const SlabLayout& slab) { return PencilLayout(Kind::XSlabs, slab); }
  static PencilLayout y_slabs(const SlabLayout& slab) { return PencilLayout(Kind::YSlabs, slab); }

  Kind kind() const { return kind_; }
  std::ptrdiff_t n() const { return n_; }
  std::ptrdiff_t rows() const { return planes_ * n_; }
  // The global (x, y) of local row r.
  std::array<std::ptrdiff_t, 2> pencil_of_row(std::ptrdiff_t row) const {
    if (kind_ == Kind::XSlabs) return {start_ + row / n_, row % n_};
    return {row / planes_, start_ + row % planes_};
  }
  // Whether the rows hold every x of each of their y values (so that x -> -x stays on the rank):
  // always for y-slabs, for x-slabs only when one rank holds the whole mesh.
  bool holds_whole_x_ranges() const { return kind_ == Kind::YSlabs || planes_ == n_; }

  friend bool operator==(const PencilLayout& a, const PencilLayout& b) {
    return a.kind_ == b.kind_ && a.n_ == b.n_ && a.planes_ == b.planes_ && a.start_ == b.start_;
  }
  friend bool operator!=(const PencilLayout& a, const PencilLayout& b) { return !(a == b); }

 private:
  PencilLayout(Kind kind, const SlabLayout& slab)
      : kind_(kind), n_(slab.n), planes_(slab.local_n0), start_(slab.local_0_start) {}
  Kind kind_;
  std::ptrdiff_t n_, planes_, start_;
};

}  // namespace bispec
