#include "bispec/triangles/shell_groups.hpp"

#include <algorithm>
#include <set>
#include <tuple>

#include "bispec/core/error.hpp"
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
  for (auto it = fields_.begin(); it != fields_.end();) it = wanted(it->first) ? std::next(it) : fields_.erase(it);
  for (auto it = folded_.begin(); it != folded_.end();) it = wanted(it->first) ? std::next(it) : folded_.erase(it);
  for (const int leg : wanted_legs)
    for (const int bin : bins) {
      const std::pair<int, int> key(leg, bin);
      if (fields_.count(key) || folded_.count(key)) continue;
      const double start = MPI_Wtime();
      if (folding_) {
        if (mesh_) mesh_->fill_zero();  // make_shell_field starts from a zero mesh
        else mesh_.emplace(layout_);
        make_shell_field(*mesh_, fft_, shells_, bin, legs_[static_cast<std::size_t>(leg)]);
        std::vector<T>& values = folded_[key];
        values.resize(folding_->size());
        folding_->gather(mesh_->real(), values.data());
      } else {
        auto [it, inserted] = fields_.emplace(key, SlabField<T>(layout_));
        make_shell_field(it->second, fft_, shells_, bin, legs_[static_cast<std::size_t>(leg)]);
      }
      build_seconds_ += MPI_Wtime() - start;
    }
}

template <class T>
std::vector<CellFolding::Segment> ShellFieldCache<T>::segments() const {
  if (folding_) return folding_->segments();
  return {{0, static_cast<std::size_t>(layout_.local_n0 * layout_.n * layout_.nz_padded()), 1.0}};
}

template <class T>
std::vector<const T*> ShellFieldCache<T>::pointers(const Leg& leg, int n_bins) const {
  std::vector<const T*> out(static_cast<std::size_t>(n_bins), nullptr);
  const int index = leg_index(leg);
  for (const auto& [key, field] : fields_)
    if (key.first == index) out[static_cast<std::size_t>(key.second)] = field.real();
  for (const auto& [key, values] : folded_)
    if (key.first == index) out[static_cast<std::size_t>(key.second)] = values.data();
  return out;
}

std::vector<Leg> distinct_legs(const std::vector<LegTriple>& products) {
  std::vector<Leg> legs;
  for (const LegTriple& p : products)
    for (const Leg* leg : {&p.a, &p.b, &p.c})
      if (std::find(legs.begin(), legs.end(), *leg) == legs.end()) legs.push_back(*leg);
  return legs;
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
  const auto shifted = [](std::vector<const T*> fields, std::size_t by) {
    for (const T*& f : fields)
      if (f) f += by;
    return fields;
  };
  for (const GroupPass& pass : passes) {
    cache.require(legs, pass.bins);
    std::vector<Triangle> subset;
    subset.reserve(pass.triangles.size());
    for (const std::size_t t : pass.triangles) subset.push_back(triangles[t]);
    for (std::size_t p = 0; p < products.size(); ++p) {
      if (first_of[p] != p) continue;
      const auto a = cache.pointers(products[p].a, n_bins), b = cache.pointers(products[p].b, n_bins);
      const auto c = cache.pointers(products[p].c, n_bins);
      for (const CellFolding::Segment& segment : segments) {
        if (segment.length == 0) continue;
        const double start = MPI_Wtime();
        const std::vector<double> sums = triangle_sums(shifted(a, segment.begin), shifted(b, segment.begin),
                                                       shifted(c, segment.begin), segment.length, subset);
        if (work) {
          work->seconds += MPI_Wtime() - start;
          work->flops += 2.0 * static_cast<double>(segment.length) * static_cast<double>(subset.size());
        }
        for (std::size_t s = 0; s < subset.size(); ++s) result[p][pass.triangles[s]] += segment.weight * sums[s];
      }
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
