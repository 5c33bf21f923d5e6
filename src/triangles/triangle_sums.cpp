#include "bispec/triangles/triangle_sums.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include "bispec/core/error.hpp"
#include "tile_kernel.hpp"

namespace bispec {

namespace {
// Elements per cache block: a block of every field of 27 shells (432 kB in float) stays in L2 while
// every tile reuses it. Measured at 128^3 (bench/): 512, 1024, 2048, 4096, 8192, 16384 floats run
// at 31, 33, 34, 35, 35, 31 GFLOP/s; smaller blocks pay the per-block work (tile set-up, prefetches,
// lane sums) more often.
constexpr std::size_t kBlock = 4096;

inline void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p, 0, 2);
#else
  (void)p;
#endif
}

// Up to kPairs pairs (i, j) and the union of their third bins. Every (pair, third) combination is
// summed; the ones that are not triangles of the list are wasted work, cheaper than the loads a
// smaller tile needs as long as the pairs' third bins mostly overlap.
struct Tile {
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> thirds;                                 // sorted
  std::vector<std::pair<std::size_t, std::size_t>> slots;  // (triangle, p * thirds.size() + m)
};

// The AVX-512 kernels where this build has them and the CPU runs them, else the build's own.
template <class T>
const KernelTable<T>& best_kernels() {
#if defined(BISPEC_TILE_KERNEL_AVX512)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return detail::avx512_kernels(T());
#endif
  return kernels<T>();
}

std::vector<Tile> make_tiles(const std::vector<Triangle>& triangles) {
  // Pairs ordered by (j, i): closed triangles with the same j and neighbouring i have third bins
  // j ≤ l ≤ about i + j + 1, so such pairs share most of them.
  std::map<std::pair<int, int>, std::vector<std::pair<int, std::size_t>>> by_pair;  // (j, i) -> (l, t)
  for (std::size_t t = 0; t < triangles.size(); ++t)
    by_pair[{triangles[t].j, triangles[t].i}].push_back({triangles[t].l, t});
  std::vector<Tile> tiles;
  std::vector<const std::vector<std::pair<int, std::size_t>>*> members;
  const auto flush = [&] {
    if (members.empty()) return;
    Tile& tile = tiles.back();
    for (const auto* list : members)
      for (const auto& lt : *list) tile.thirds.push_back(lt.first);
    std::sort(tile.thirds.begin(), tile.thirds.end());
    tile.thirds.erase(std::unique(tile.thirds.begin(), tile.thirds.end()), tile.thirds.end());
    for (std::size_t p = 0; p < members.size(); ++p)
      for (const auto& [l, t] : *members[p]) {
        const auto m = static_cast<std::size_t>(
            std::lower_bound(tile.thirds.begin(), tile.thirds.end(), l) - tile.thirds.begin());
        tile.slots.push_back({t, p * tile.thirds.size() + m});
      }
    members.clear();
  };
  // Greedy: a pair joins the open tile if it has the same j and at least half of the tile's
  // combinations stay useful.
  std::size_t useful = 0;
  std::vector<int> thirds;
  for (const auto& [key, list] : by_pair) {
    std::vector<int> merged = thirds;
    for (const auto& lt : list) merged.push_back(lt.first);
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    const bool joins = !members.empty() && members.size() < static_cast<std::size_t>(kPairs) &&
                       tiles.back().pairs.front().second == key.first &&
                       2 * (useful + list.size()) >= (members.size() + 1) * merged.size();
    if (!joins) {
      flush();
      tiles.emplace_back();
      useful = 0;
      merged.clear();
      for (const auto& lt : list) merged.push_back(lt.first);
      std::sort(merged.begin(), merged.end());
      merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    }
    tiles.back().pairs.push_back({key.second, key.first});
    members.push_back(&list);
    useful += list.size();
    thirds = std::move(merged);
  }
  flush();
  return tiles;
}
}  // namespace

std::size_t triangle_sum_block() { return kBlock; }

template <class T>
struct TriangleSums<T>::Tiles {
  std::vector<Tile> tiles;
  std::size_t widest = 0;
};

template <class T>
TriangleSums<T>::TriangleSums(const std::vector<Triangle>& triangles)
    : triangles_(triangles), tiles_(std::make_unique<Tiles>()) {
  tiles_->tiles = make_tiles(triangles);
  for (const Tile& tile : tiles_->tiles)
    tiles_->widest = std::max(tiles_->widest, tile.pairs.size() * tile.thirds.size());
}

template <class T>
TriangleSums<T>::~TriangleSums() = default;

template <class T>
void TriangleSums<T>::add(const std::vector<const T*>& a, const std::vector<const T*>& b,
                          const std::vector<const T*>& c, std::size_t length, std::vector<double>& total) const {
  add({Product{a, b, c}}, length, {&total});
}

template <class T>
void TriangleSums<T>::add(const std::vector<Product>& products, std::size_t length,
                          const std::vector<std::vector<double>*>& totals) const {
  if (totals.size() != products.size())
    throw Error("triangle sums", "one list of sums per product is needed");
  const std::vector<Tile>& tiles = tiles_->tiles;
  const std::vector<Triangle>& triangles = triangles_;
  const std::size_t widest = tiles_->widest;
  const std::size_t n_blocks = (length + kBlock - 1) / kBlock;
  const std::size_t n_products = products.size();
  const KernelTable<T>& kernel = best_kernels<T>();
  // Every field block the call reads, to prefetch the next block while this one is summed.
  std::vector<const T*> streams;
  for (const Product& product : products)
    for (const Triangle& t : triangles)
      for (const T* f : {product.a[static_cast<std::size_t>(t.i)], product.b[static_cast<std::size_t>(t.j)],
                         product.c[static_cast<std::size_t>(t.l)]})
        streams.push_back(f);
  std::sort(streams.begin(), streams.end());
  streams.erase(std::unique(streams.begin(), streams.end()), streams.end());
  // Each thread sums a fixed (static) set of blocks into its own row per product, the first
  // thread's rows starting from the running totals; the rows are added in thread order, so a given
  // thread count always gives the same result, and one thread adds block after block to the totals.
  // Every product's block sums are those of a call for that product alone: the products share the
  // sweep over the blocks (each block's fields read from memory once for all of them), not a sum.
  const auto n_threads = static_cast<std::size_t>(omp_get_max_threads());
  std::vector<std::vector<std::vector<double>>> per_thread(
      n_threads, std::vector<std::vector<double>>(n_products, std::vector<double>(triangles.size(), 0.0)));
  for (std::size_t p = 0; p < n_products; ++p) per_thread.front()[p] = *totals[p];
#pragma omp parallel
  {
    std::vector<std::vector<double>>& sums = per_thread[static_cast<std::size_t>(omp_get_thread_num())];
    std::vector<double> block_sums(widest);
#pragma omp for schedule(static)
    for (std::size_t block = 0; block < n_blocks; ++block) {
      const std::size_t start = block * kBlock;
      const std::size_t count = std::min(kBlock, length - start);
      if (start + kBlock < length) {
        const std::size_t next = std::min(kBlock, length - start - kBlock);
        for (const T* f : streams)
          for (std::size_t x = 0; x < next; x += 64 / sizeof(T)) prefetch(f + start + kBlock + x);
      }
      // Products inside the tiles: a tile's fields of every product are summed while in cache.
      for (const Tile& tile : tiles) {
        const std::size_t np = tile.pairs.size(), nt = tile.thirds.size();
        for (std::size_t q = 0; q < n_products; ++q) {
          const Product& product = products[q];
          const T* first[kPairs];
          for (std::size_t p = 0; p < np; ++p)
            first[p] = product.a[static_cast<std::size_t>(tile.pairs[p].first)] + start;
          const T* second = product.b[static_cast<std::size_t>(tile.pairs.front().second)] + start;
          // Thirds in near-equal groups of at most kThirds (7 as 4 + 3, not 6 + 1: a group of one
          // third needs nearly as many loads as multiply-adds).
          const std::size_t n_groups = (nt + kThirds - 1) / kThirds;
          for (std::size_t g = 0, m = 0; g < n_groups; ++g) {
            const std::size_t nm = (nt - m) / (n_groups - g);
            const T* third[kThirds];
            for (std::size_t k = 0; k < nm; ++k)
              third[k] = product.c[static_cast<std::size_t>(tile.thirds[m + k])] + start;
            kernel[np - 1][nm - 1](first, second, third, count, block_sums.data() + m, nt);
            m += nm;
          }
          std::vector<double>& out = sums[q];
          for (const auto& [t, slot] : tile.slots) out[t] += block_sums[slot];
        }
      }
    }
  }
  for (std::size_t p = 0; p < n_products; ++p) {
    std::vector<double>& total = *totals[p];
    total = per_thread.front()[p];
    for (std::size_t row = 1; row < per_thread.size(); ++row)
      for (std::size_t t = 0; t < total.size(); ++t) total[t] += per_thread[row][p][t];
  }
}

template <class T>
std::vector<double> triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                  const std::vector<const T*>& c, std::size_t length,
                                  const std::vector<Triangle>& triangles) {
  std::vector<double> sums(triangles.size(), 0.0);
  TriangleSums<T>(triangles).add(a, b, c, length, sums);
  return sums;
}

template class TriangleSums<float>;
template class TriangleSums<double>;
template std::vector<double> triangle_sums<float>(const std::vector<const float*>&,
                                                  const std::vector<const float*>&,
                                                  const std::vector<const float*>&, std::size_t,
                                                  const std::vector<Triangle>&);
template std::vector<double> triangle_sums<double>(const std::vector<const double*>&,
                                                   const std::vector<const double*>&,
                                                   const std::vector<const double*>&, std::size_t,
                                                   const std::vector<Triangle>&);

}  // namespace bispec
