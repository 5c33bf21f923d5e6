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

// Shell fields (weight, bin) held for the current pass. With a CellFolding (isotropic weights only,
// never the density: cell_folding.hpp) each field is built in one reused mesh and only its folded
// cells are kept.
template <class T>
class ShellFieldCache {
 public:
  ShellFieldCache(const SlabLayout& layout, const PrunedShellFft<T>& fft, const ShellModes& shells,
                  const SlabField<double>* delta, const CellFolding* folding = nullptr)
      : layout_(layout), fft_(fft), shells_(shells), delta_(delta), folding_(folding) {}

  // Afterwards exactly the fields `weights` × `bins` are held: others are freed first, missing ones
  // built.
  void require(const std::vector<ShellWeight>& weights, const std::vector<int>& bins);
  // Per bin, the values of field `weight` (nullptr where it is not held): the padded real-space rows,
  // or the folded cells.
  std::vector<const T*> pointers(ShellWeight weight, int n_bins) const;
  // The stretches of those values to sum over and their weights: the whole padded storage once, or
  // the folding's segments.
  std::vector<CellFolding::Segment> segments() const;
  double build_seconds() const { return build_seconds_; }  // filling and transforming the fields

 private:
  const SlabLayout& layout_;
  const PrunedShellFft<T>& fft_;
  const ShellModes& shells_;
  const SlabField<double>* delta_;
  const CellFolding* folding_;
  std::map<std::pair<int, int>, SlabField<T>> fields_;     // (weight, bin), without folding
  std::map<std::pair<int, int>, std::vector<T>> folded_;  // (weight, bin), with folding
  std::optional<SlabField<T>> mesh_;                       // where folded fields are built
  double build_seconds_ = 0;
};

// This rank's time in the triangle-sum kernel and the flops it did (2 per field value per triangle,
// as bench/bench_kernels counts them).
struct KernelWork {
  double seconds = 0, flops = 0;
};

// One product per leg: Σ_x A(x) B(x) C(x) with A, B, C the fields of the given weights.
struct LegWeights {
  ShellWeight a, b, c;
};

// Collective-free: the local (this rank's) sums of every product in `products` for every triangle,
// pass by pass, result[p][t]. `weights` lists every weight the products use.
template <class T>
std::vector<std::vector<double>> grouped_triangle_sums(ShellFieldCache<T>& cache, const std::vector<GroupPass>& passes,
                                                       const std::vector<Triangle>& triangles, int n_bins,
                                                       const std::vector<ShellWeight>& weights,
                                                       const std::vector<LegWeights>& products,
                                                       KernelWork* work = nullptr);

extern template class ShellFieldCache<float>;
extern template class ShellFieldCache<double>;

}  // namespace bispec
