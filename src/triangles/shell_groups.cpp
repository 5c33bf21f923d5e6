#include "bispec/triangles/shell_groups.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "bispec/core/error.hpp"
#include "bispec/core/memory_reuse.hpp"
#include "bispec/triangles/triangle_sums.hpp"

namespace bispec {

std::vector<GroupPass> group_passes(const std::vector<Triangle>& triangles, int n_bins, int group_size) {
  const int size = std::max(1, std::min(group_size, n_bins));
  const auto group_of = [size](int bin) { return bin / size; };
  // Triangles by their group triple, in the nested order a ≤ b ≤ c.
  std::map<std::tuple<int, int, int>, std::vector<std::size_t>> by_triple;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    by_triple[{group_of(triangles[t].i), group_of(triangles[t].j), group_of(triangles[t].l)}].push_back(t);
  std::vector<GroupPass> passes;
  for (const auto& [triple, members] : by_triple) {
    const auto [a, b, c] = triple;
    std::set<int> bins;
    for (const int g : {a, b, c})
      for (int bin = g * size; bin < std::min(n_bins, (g + 1) * size); ++bin) bins.insert(bin);
    passes.push_back({std::vector<int>(bins.begin(), bins.end()), members});
  }
  return passes;
}

std::size_t shell_builds(const std::vector<GroupPass>& passes, int fields_per_bin) {
  std::size_t builds = 0;
  std::vector<int> held;
  for (const GroupPass& pass : passes) {
    for (const int bin : pass.bins)
      if (!std::binary_search(held.begin(), held.end(), bin)) ++builds;
    held = pass.bins;
  }
  return builds * static_cast<std::size_t>(fields_per_bin);
}

template <class T>
ShellFieldCache<T>::ShellFieldCache(const SlabLayout& layout, const PrunedShellFft<T>& fft, const ShellModes& shells,
                                    const CellFolding* folding)
    : layout_(layout), fft_(fft), shells_(shells), folding_(folding) {
  if (folding_ && folding_->rows() != fft_.output_layout())
    throw Error("shell fields", "the cell folding was made for another layout than the shell transform's output");
  if (!folding_ && fft_.chunk_rows() <= 0 && fft_.rows() > 0)
    throw Error("shell fields", "the shell transform was made without chunk plans");
}

std::ptrdiff_t shell_chunk_rows(const SlabLayout& layout) {
  const auto block = static_cast<std::ptrdiff_t>(triangle_sum_block());
  std::ptrdiff_t a = block, b = layout.nz_padded();  // the rows: block / gcd(block, nz_padded)
  while (b != 0) a = std::exchange(b, a % b);
  return std::max<std::ptrdiff_t>(1, std::min(block / a, layout.local_n0 * layout.n));
}

template <class T>
int ShellFieldCache<T>::leg_index(const Leg& leg) const {
  const auto found = std::find(legs_.begin(), legs_.end(), leg);
  return found == legs_.end() ? -1 : static_cast<int>(found - legs_.begin());
}

template <class T>
void ShellFieldCache<T>::require(const std::vector<Leg>& legs, const std::vector<int>& bins) {
  if (folding_)
    for (const Leg& leg : legs)
      if (!leg.isotropic())
        throw Error("shell fields", "cell folding needs isotropic legs (no density, weights of |n| only); leg " +
                                        leg.weight.name() + (leg.field ? " on a density" : "") + " is not");
  std::vector<int> wanted_legs;
  for (const Leg& leg : legs) {
    if (leg_index(leg) < 0) legs_.push_back(leg);
    wanted_legs.push_back(leg_index(leg));
  }
  const auto wanted = [&](const std::pair<int, int>& key) {
    return std::find(wanted_legs.begin(), wanted_legs.end(), key.first) != wanted_legs.end() &&
           std::find(bins.begin(), bins.end(), key.second) != bins.end();
  };
  for (auto it = spectra_.begin(); it != spectra_.end();) it = wanted(it->first) ? std::next(it) : spectra_.erase(it);
  for (auto it = chunks_.begin(); it != chunks_.end();) it = wanted(it->first) ? std::next(it) : chunks_.erase(it);
  for (auto it = folded_.begin(); it != folded_.end();) it = wanted(it->first) ? std::next(it) : folded_.erase(it);
  loaded_ = Piece();
  for (const int bin : bins) {
    // The bin's fields not held yet, from one pass over its modes (shell_mode_values).
    std::vector<std::pair<int, int>> keys;
    std::vector<Leg> missing;
    for (const int leg : wanted_legs) {
      const std::pair<int, int> key(leg, bin);
      if (spectra_.count(key) || folded_.count(key)) continue;
      keys.push_back(key);
      missing.push_back(legs_[static_cast<std::size_t>(leg)]);
    }
    if (keys.empty()) continue;
    const double start = MPI_Wtime();
    if (!mesh_) mesh_.emplace(layout_);
    const std::vector<std::vector<std::complex<T>>> values = shell_mode_values<T>(layout_, shells_, bin, missing);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (folding_) {
        make_shell_field(*mesh_, fft_, shells_, bin, values[k]);
        std::vector<T>& folded = folded_[keys[k]];
        resize_populated(folded, folding_->size());  // fresh pages mapped in one call
        folding_->gather(mesh_->real(), folded.data());
        mesh_->fill_zero();  // make_shell_field starts from a zero mesh
      } else {
        // spectrum() leaves the mesh zero again.
        scatter_shell_modes(*mesh_, shells_, bin, values[k]);
        fft_.spectrum(*mesh_, shells_.band[static_cast<std::size_t>(bin)], spectra_[keys[k]]);
      }
    }
    build_seconds_ += MPI_Wtime() - start;
  }
  // Without folding the mesh is only where fields are built: its memory serves the real rows next.
  if (!folding_) mesh_.reset();
}

template <class T>
std::vector<CellFolding::Segment> ShellFieldCache<T>::segments() const {
  if (folding_) return folding_->segments();
  return {{0, static_cast<std::size_t>(layout_.local_n0 * layout_.n * layout_.nz_padded()), 1.0}};
}

template <class T>
std::vector<typename ShellFieldCache<T>::Piece> ShellFieldCache<T>::pieces(const CellFolding::Segment& segment) const {
  if (folding_) return {{segment.begin, segment.length}};
  const std::size_t chunk = static_cast<std::size_t>(fft_.chunk_rows() * layout_.nz_padded());
  std::vector<Piece> out;
  for (std::size_t at = 0; at < segment.length; at += chunk)
    out.push_back({segment.begin + at, std::min(chunk, segment.length - at)});
  return out;
}

template <class T>
void ShellFieldCache<T>::load(const Piece& piece) {
  loaded_ = piece;
  if (folding_) return;
  const double start = MPI_Wtime();
  const auto row = static_cast<std::size_t>(layout_.nz_padded());
  if (piece.begin % row != 0 || piece.length % row != 0)
    throw Error("shell fields", "a piece of the shell fields that is not whole rows");
  for (const auto& [key, spectrum] : spectra_) {
    Buffer& chunk = chunks_[key];
    chunk.reserve(static_cast<std::size_t>(fft_.chunk_rows()) * row / 2);
    fft_.to_real(spectrum, static_cast<std::ptrdiff_t>(piece.begin / row), static_cast<std::ptrdiff_t>(piece.length / row),
                 reinterpret_cast<T*>(chunk.data));
  }
  build_seconds_ += MPI_Wtime() - start;
}

template <class T>
std::vector<const T*> ShellFieldCache<T>::pointers(const Leg& leg, int n_bins) const {
  std::vector<const T*> out(static_cast<std::size_t>(n_bins), nullptr);
  const int index = leg_index(leg);
  for (const auto& [key, chunk] : chunks_)
    if (key.first == index) out[static_cast<std::size_t>(key.second)] = reinterpret_cast<const T*>(chunk.data);
  for (const auto& [key, values] : folded_)
    if (key.first == index) out[static_cast<std::size_t>(key.second)] = values.data() + loaded_.begin;
  return out;
}

std::vector<Leg> distinct_legs(const std::vector<LegTriple>& products) {
  std::vector<Leg> legs;
  for (const LegTriple& p : products)
    for (const Leg* leg : {&p.a, &p.b, &p.c})
      if (std::find(legs.begin(), legs.end(), *leg) == legs.end()) legs.push_back(*leg);
  return legs;
}

std::vector<std::vector<std::size_t>> weight_families(const std::vector<LegTriple>& products) {
  std::vector<std::set<std::string>> keys;  // each family's weights
  std::vector<std::vector<std::size_t>> families;
  std::vector<std::size_t> unweighted;
  for (std::size_t p = 0; p < products.size(); ++p) {
    std::set<std::string> key;
    for (const Leg* leg : {&products[p].a, &products[p].b, &products[p].c})
      if (!leg->weight.is_unit()) key.insert(leg->weight.name());
    if (key.empty()) {
      unweighted.push_back(p);
      continue;
    }
    const auto family = static_cast<std::size_t>(std::find(keys.begin(), keys.end(), key) - keys.begin());
    if (family == keys.size()) {
      keys.push_back(key);
      families.emplace_back();
    }
    families[family].push_back(p);
  }
  if (families.empty()) families.emplace_back();
  std::vector<std::size_t>& first = families.front();
  first.insert(first.end(), unweighted.begin(), unweighted.end());
  std::sort(first.begin(), first.end());
  if (first.empty()) families.clear();
  return families;
}

template <class T>
std::vector<std::vector<double>> grouped_triangle_sums(ShellFieldCache<T>& cache, const std::vector<GroupPass>& passes,
                                                       const std::vector<Triangle>& triangles, int n_bins,
                                                       const std::vector<LegTriple>& products,
                                                       KernelWork* work) {
  std::vector<std::vector<double>> result(products.size(), std::vector<double>(triangles.size(), 0.0));
  if (passes.empty()) return result;
  const std::vector<Leg> legs = distinct_legs(products);
  // A product listed twice (the same legs, e.g. a cross combination of an input with itself) is
  // summed once and copied.
  std::vector<std::size_t> first_of(products.size());
  for (std::size_t p = 0; p < products.size(); ++p)
    first_of[p] = static_cast<std::size_t>(std::find(products.begin(), products.end(), products[p]) - products.begin());
  const std::vector<CellFolding::Segment> segments = cache.segments();
  for (const GroupPass& pass : passes) {
    cache.require(legs, pass.bins);
    std::vector<Triangle> subset;
    subset.reserve(pass.triangles.size());
    for (const std::size_t t : pass.triangles) subset.push_back(triangles[t]);
    const TriangleSums<T> kernel(subset);
    for (const CellFolding::Segment& segment : segments) {
      if (segment.length == 0) continue;
      // Each product's sums over the segment, piece after piece.
      std::vector<std::vector<double>> sums(products.size());
      for (std::size_t p = 0; p < products.size(); ++p)
        if (first_of[p] == p) sums[p].assign(subset.size(), 0.0);
      for (const auto& piece : cache.pieces(segment)) {
        cache.load(piece);
        // Every product of the pass in one sweep over the piece (TriangleSums::add of a list).
        std::vector<typename TriangleSums<T>::Product> fields;
        std::vector<std::vector<double>*> into;
        for (std::size_t p = 0; p < products.size(); ++p) {
          if (first_of[p] != p) continue;
          fields.push_back({cache.pointers(products[p].a, n_bins), cache.pointers(products[p].b, n_bins),
                            cache.pointers(products[p].c, n_bins)});
          into.push_back(&sums[p]);
        }
        const double start = MPI_Wtime();
        kernel.add(fields, piece.length, into);
        if (work) {
          work->seconds += MPI_Wtime() - start;
          work->flops += 2.0 * static_cast<double>(piece.length) * static_cast<double>(subset.size()) *
                         static_cast<double>(fields.size());
        }
      }
      for (std::size_t p = 0; p < products.size(); ++p)
        if (first_of[p] == p)
          for (std::size_t s = 0; s < subset.size(); ++s) result[p][pass.triangles[s]] += segment.weight * sums[p][s];
    }
  }
  for (std::size_t p = 0; p < products.size(); ++p)
    if (first_of[p] != p) result[p] = result[first_of[p]];
  return result;
}

template class ShellFieldCache<float>;
template class ShellFieldCache<double>;
template std::vector<std::vector<double>> grouped_triangle_sums<float>(
    ShellFieldCache<float>&, const std::vector<GroupPass>&, const std::vector<Triangle>&, int,
    const std::vector<LegTriple>&, KernelWork*);
template std::vector<std::vector<double>> grouped_triangle_sums<double>(
    ShellFieldCache<double>&, const std::vector<GroupPass>&, const std::vector<Triangle>&, int,
    const std::vector<LegTriple>&, KernelWork*);

}  // namespace bispec
