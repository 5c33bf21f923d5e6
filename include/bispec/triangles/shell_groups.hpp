#pragma once
// Triangle sums with the shells in groups, for when the fields of every shell do not fit in memory
// (docs/conventions.md: Performance options --memory-budget). Shells are split into groups of at most `group_size` bins;
// for every triple of groups a ≤ b ≤ c that holds triangles, the fields of the three groups are held
// at once and the triangles (i ∈ a, j ∈ b, l ∈ c) summed. Each group's fields are rebuilt (one inverse
// FFT per field) for every pass that needs them and does not hold them yet, so memory goes down to
// 3 groups while the FFT count goes up; with one group (the default) every field is built once.
#include <cstddef>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/shells/leg.hpp"
#include "bispec/shells/shell_fields.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "bispec/triangles/cell_folding.hpp"

namespace bispec {

struct GroupPass {
  std::vector<int> bins;              // the union of the pass's groups, ascending
  std::vector<std::size_t> triangles; // indices into the triangle list
};

// Passes in the order a ≤ b ≤ c (consecutive passes share groups a and b). group_size >= n_bins
// gives one pass holding every bin and triangle. Triangles must be sorted (i ≤ j ≤ l).
std::vector<GroupPass> group_passes(const std::vector<Triangle>& triangles, int n_bins, int group_size);

// How many shell fields a list of passes builds, for `fields_per_bin` fields of each bin, when each
// pass keeps what it shares with the one before.
std::size_t shell_builds(const std::vector<GroupPass>& passes, int fields_per_bin);

// Shell fields (leg, bin) held for the current pass, all in the pruned transform's output layout.
// Without a CellFolding a field is held as its transform but for the last pass
// (PrunedShellFft::Spectrum, about band/(n/2) of the real field's memory) and made real a chunk of
// rows at a time when summed (load()); the transform must have been made with chunk_rows > 0
// (shell_chunk_rows). With a CellFolding (isotropic legs only, never a density: cell_folding.hpp)
// each field is built in one reused mesh and only its folded cells are kept; a leg that is not
// isotropic is refused.
template <class T>
class ShellFieldCache {
 public:
  // A stretch of the values summed: [begin, begin + length) of one of segments().
  struct Piece {
    std::size_t begin = 0, length = 0;
  };

  // Throws if `folding` was made for another layout than the one `fft` leaves its fields in, or,
  // without one, if `fft` has no chunk plans.
  ShellFieldCache(const SlabLayout& layout, const PrunedShellFft<T>& fft, const ShellModes& shells,
                  const CellFolding* folding = nullptr);

  // Afterwards exactly the fields `legs` × `bins` are held: others are freed first, missing ones
  // built. Throws (before building anything) for a leg that cannot be folded when folding.
  void require(const std::vector<Leg>& legs, const std::vector<int>& bins);
  // The stretches of values to sum over and their weights: the whole padded storage once, or the
  // folding's segments.
  std::vector<CellFolding::Segment> segments() const;
  // The pieces a segment is summed in, in order: chunks of shell_chunk_rows rows without folding
  // (each a multiple of triangle_sum_block() values but the last), the segment whole with it.
  std::vector<Piece> pieces(const CellFolding::Segment& segment) const;
  // Makes the held fields' values over `piece` available to pointers(): without folding, the last
  // pass of every held field's transform over those rows.
  void load(const Piece& piece);
  // Per bin, the values of the loaded piece of the fields of `leg` (nullptr where it is not held).
  std::vector<const T*> pointers(const Leg& leg, int n_bins) const;
  // Where the held fields' rows sit.
  PencilLayout rows() const { return fft_.output_layout(); }
  double build_seconds() const { return build_seconds_; }  // filling and transforming the fields

 private:
  using Spectrum = typename PrunedShellFft<T>::Spectrum;
  using Buffer = typename PrunedShellFft<T>::Buffer;
  int leg_index(const Leg& leg) const;  // in legs_, -1 if never seen
  const SlabLayout& layout_;
  const PrunedShellFft<T>& fft_;
  const ShellModes& shells_;
  const CellFolding* folding_;
  std::vector<Leg> legs_;                                  // every leg seen, indexed by the keys below
  std::map<std::pair<int, int>, Spectrum> spectra_;        // (leg, bin), without folding
  std::map<std::pair<int, int>, Buffer> chunks_;           // their real rows of the loaded piece
  std::map<std::pair<int, int>, std::vector<T>> folded_;  // (leg, bin), with folding
  std::optional<SlabField<T>> mesh_;                       // where fields are built (zero between them)
  Piece loaded_;
  double build_seconds_ = 0;
};

// The rows of the chunks in which ShellFieldCache makes fields real: the fewest whose values are a
// multiple of triangle_sum_block() (so that the chunked sums have the bits of whole-slab ones),
// at most the rank's rows.
std::ptrdiff_t shell_chunk_rows(const SlabLayout& layout);

// This rank's time in the triangle-sum kernel and the flops it did (2 per field value per triangle,
// as bench/bench_kernels counts them).
struct KernelWork {
  double seconds = 0, flops = 0;
};

// The distinct legs of `products`, in order of first use.
std::vector<Leg> distinct_legs(const std::vector<LegTriple>& products);

// The indices of `products` in families by the weights of their weighted legs (the ModeWeight
// names of the legs whose weight is not 1), families in order of first use; products of unit
// weights only join the first family. Summed family after family on one ShellFieldCache in one
// pass, the unweighted fields are built once and held throughout and each family's weighted fields
// replace the previous family's (require() frees them first): the L_2 legs, then the L_4 legs of the
// multipoles (docs/conventions.md: Redshift space) instead of both at once.
std::vector<std::vector<std::size_t>> weight_families(const std::vector<LegTriple>& products);

// Collective-free: the local (this rank's) sums Σ_x A_i(x) B_j(x) C_l(x) of every product (A, B, C)
// in `products` for every triangle, pass by pass, result[p][t]. Each leg's fields are built once per
// pass however many products use it, a product listed twice is summed once, and the products of a
// pass are summed in one sweep over each piece of the fields (TriangleSums::add of a list).
template <class T>
std::vector<std::vector<double>> grouped_triangle_sums(ShellFieldCache<T>& cache, const std::vector<GroupPass>& passes,
                                                       const std::vector<Triangle>& triangles, int n_bins,
                                                       const std::vector<LegTriple>& products,
                                                       KernelWork* work = nullptr);

extern template class ShellFieldCache<float>;
extern template class ShellFieldCache<double>;

}  // namespace bispec
