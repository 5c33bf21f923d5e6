#include "bispec/triangles/triangle_sums.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace bispec {

namespace {
// Elements per cache block: a block of every field of 27 shells (432 kB in float) stays in L2 while
// every tile reuses it. Measured at 128^3 (bench/): 512, 1024, 2048, 4096, 8192, 16384 floats run
// at 31, 33, 34, 35, 35, 31 GFLOP/s; smaller blocks pay the per-block work (tile set-up, prefetches,
// lane sums) more often.
constexpr std::size_t kBlock = 4096;
// Elements per partial sum in registers: 16 terms per SIMD lane, as before the 2-D blocking, so
// the float rounding stays at the level of the fields' own. The chunks' lanes are then added in T
// over the block (a second, short level: at most kBlock / kChunk terms) and the lanes in double.
constexpr std::size_t kChunk = 256;
// Register tile: kPairs pairs (i, j) with the same j times up to kThirds third fields l, i.e.
// kPairs + 1 + kThirds loads feed kPairs * kThirds multiply-adds (24 accumulators of the 32 AVX-512
// registers). The pair products are formed in registers, not stored: storing them cost a third of
// the multiply-adds' time.
constexpr int kPairs = 4;
constexpr int kThirds = 6;

// One SIMD register of T and the few operations the kernel needs. Every triangle's sum goes
// through the same operations in the same order whichever tile it sits in, so a triangle's result
// does not depend on the other triangles in the list (shell groups rely on that).
#if defined(__AVX512F__)
// The 8 lanes' sum in a fixed order. (The masked forms with a zero source avoid GCC 12's
// -Wuninitialized false alarms in the unmasked intrinsics.)
inline double sum_lanes(__m512d v) {
  const __m256d a =
      _mm256_add_pd(_mm512_maskz_extractf64x4_pd(0xF, v, 0), _mm512_maskz_extractf64x4_pd(0xF, v, 1));
  const __m128d b = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
  return _mm_cvtsd_f64(_mm_add_sd(b, _mm_unpackhi_pd(b, b)));
}

// GCC otherwise folds the loads into every multiply-add's memory operand, loading each product
// and third P or M times instead of once: an empty asm that "modifies" the register forbids that.
template <class R>
inline void keep_in_register(R& r) {
#if defined(__GNUC__)
  __asm__("" : "+v"(r));
#else
  (void)r;
#endif
}

template <class T>
struct Simd;
template <>
struct Simd<float> {
  using reg = __m512;
  static constexpr int width = 16;
  static reg zero() { return _mm512_setzero_ps(); }
  static reg load(const float* p) { return _mm512_loadu_ps(p); }
  static reg load_first(const float* p, int n) {
    return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << n) - 1u), p);
  }
  static reg mul(reg a, reg b) { return _mm512_mul_ps(a, b); }
  static reg fma(reg a, reg b, reg acc) { return _mm512_fmadd_ps(a, b, acc); }
  static reg add(reg a, reg b) { return _mm512_add_ps(a, b); }
  static void pin(reg& r) { keep_in_register(r); }
  static double sum(reg r) {
    const __m512d bits = _mm512_castps_pd(r);
    const auto half = [](__m512d whole, int upper) {
      return _mm256_castpd_ps(upper ? _mm512_maskz_extractf64x4_pd(0xF, whole, 1)
                                    : _mm512_maskz_extractf64x4_pd(0xF, whole, 0));
    };
    const __m512d lo = _mm512_maskz_cvtps_pd(0xFF, half(bits, 0));
    const __m512d hi = _mm512_maskz_cvtps_pd(0xFF, half(bits, 1));
    return sum_lanes(_mm512_add_pd(lo, hi));
  }
};
template <>
struct Simd<double> {
  using reg = __m512d;
  static constexpr int width = 8;
  static reg zero() { return _mm512_setzero_pd(); }
  static reg load(const double* p) { return _mm512_loadu_pd(p); }
  static reg load_first(const double* p, int n) {
    return _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << n) - 1u), p);
  }
  static reg mul(reg a, reg b) { return _mm512_mul_pd(a, b); }
  static reg fma(reg a, reg b, reg acc) { return _mm512_fmadd_pd(a, b, acc); }
  static reg add(reg a, reg b) { return _mm512_add_pd(a, b); }
  static void pin(reg& r) { keep_in_register(r); }
  static double sum(reg r) { return sum_lanes(r); }
};
#else
// Portable fallback: 64 bytes of lanes as plain arrays (the compiler vectorises what it can).
template <class T>
struct Simd {
  static constexpr int width = static_cast<int>(64 / sizeof(T));
  struct reg {
    T v[width];
  };
  static reg zero() { return reg{}; }
  static reg load(const T* p) {
    reg r;
    for (int w = 0; w < width; ++w) r.v[w] = p[w];
    return r;
  }
  static reg load_first(const T* p, int n) {
    reg r{};
    for (int w = 0; w < n; ++w) r.v[w] = p[w];
    return r;
  }
  static reg mul(reg a, const reg& b) {
#pragma omp simd
    for (int w = 0; w < width; ++w) a.v[w] *= b.v[w];
    return a;
  }
  // A multiply and an add (fused only where the compiler contracts them, the same way everywhere).
  static reg fma(const reg& a, const reg& b, reg acc) {
#pragma omp simd
    for (int w = 0; w < width; ++w) acc.v[w] += a.v[w] * b.v[w];
    return acc;
  }
  static reg add(reg a, const reg& b) {
#pragma omp simd
    for (int w = 0; w < width; ++w) a.v[w] += b.v[w];
    return a;
  }
  static void pin(reg&) {}
  static double sum(const reg& r) {
    double s = 0;
    for (int w = 0; w < width; ++w) s += static_cast<double>(r.v[w]);
    return s;
  }
};
#endif

// out[p * stride + m] = Σ_x (a_p[x] b[x]) third_m[x] over `count` elements, for P fields a_p that
// share the second field b, and M thirds. The pair product is rounded to T before the multiply-add,
// as a stored product would be, so the result does not depend on P or M.
template <class T, int P, int M>
void tile_kernel(const T* const* a, const T* b, const T* const* third, std::size_t count, double* out,
                 std::size_t stride) {
  using S = Simd<T>;
  using R = typename S::reg;
  constexpr std::size_t W = S::width;
  R level2[P][M];
  for (int p = 0; p < P; ++p)
    for (int m = 0; m < M; ++m) level2[p][m] = S::zero();
  for (std::size_t chunk = 0; chunk < count; chunk += kChunk) {
    const std::size_t end = std::min(count, chunk + kChunk);
    R acc[P][M];
    for (int p = 0; p < P; ++p)
      for (int m = 0; m < M; ++m) acc[p][m] = S::zero();
    // (The main and the masked step are written out twice: through a lambda GCC keeps the
    // accumulators in memory.)
    std::size_t x = chunk;
    for (; x + W <= end; x += W) {
      const R bv = S::load(b + x);
      R pv[P];
      for (int p = 0; p < P; ++p) {
        pv[p] = S::mul(S::load(a[p] + x), bv);
        S::pin(pv[p]);
      }
      for (int m = 0; m < M; ++m) {
        R cv = S::load(third[m] + x);
        S::pin(cv);
        for (int p = 0; p < P; ++p) acc[p][m] = S::fma(pv[p], cv, acc[p][m]);
      }
    }
    if (x < end) {  // a slab whose length is not a multiple of the SIMD width
      const int left = static_cast<int>(end - x);
      const R bv = S::load_first(b + x, left);
      R pv[P];
      for (int p = 0; p < P; ++p) pv[p] = S::mul(S::load_first(a[p] + x, left), bv);
      for (int m = 0; m < M; ++m) {
        const R cv = S::load_first(third[m] + x, left);
        for (int p = 0; p < P; ++p) acc[p][m] = S::fma(pv[p], cv, acc[p][m]);
      }
    }
    for (int p = 0; p < P; ++p)
      for (int m = 0; m < M; ++m) level2[p][m] = S::add(level2[p][m], acc[p][m]);
  }
  for (int p = 0; p < P; ++p)
    for (int m = 0; m < M; ++m) out[static_cast<std::size_t>(p) * stride + m] = S::sum(level2[p][m]);
}

inline void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p, 0, 2);
#else
  (void)p;
#endif
}

template <class T>
using Kernel = void (*)(const T* const*, const T*, const T* const*, std::size_t, double*, std::size_t);

template <class T, int P, std::size_t... M>
constexpr std::array<Kernel<T>, kThirds> kernel_row(std::index_sequence<M...>) {
  return {&tile_kernel<T, P, static_cast<int>(M) + 1>...};
}

// kernels<T>()[P - 1][M - 1] sums P products against M thirds.
template <class T>
const std::array<std::array<Kernel<T>, kThirds>, kPairs>& kernels() {
  static const std::array<std::array<Kernel<T>, kThirds>, kPairs> table = {
      kernel_row<T, 1>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 2>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 3>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 4>(std::make_index_sequence<kThirds>())};
  return table;
}

// Up to kPairs pairs (i, j) and the union of their third bins. Every (pair, third) combination is
// summed; the ones that are not triangles of the list are wasted work, cheaper than the loads a
// smaller tile needs as long as the pairs' third bins mostly overlap.
struct Tile {
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> thirds;                                 // sorted
  std::vector<std::pair<std::size_t, std::size_t>> slots;  // (triangle, p * thirds.size() + m)
};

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

template <class T>
std::vector<double> triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                  const std::vector<const T*>& c, std::size_t length,
                                  const std::vector<Triangle>& triangles) {
  const std::vector<Tile> tiles = make_tiles(triangles);
  std::size_t widest = 0;
  for (const Tile& tile : tiles) widest = std::max(widest, tile.pairs.size() * tile.thirds.size());
  const std::size_t n_blocks = (length + kBlock - 1) / kBlock;
  const auto& kernel = kernels<T>();
  // Every field block the call reads, to prefetch the next block while this one is summed.
  std::vector<const T*> streams;
  for (const Triangle& t : triangles)
    for (const T* f : {a[static_cast<std::size_t>(t.i)], b[static_cast<std::size_t>(t.j)],
                       c[static_cast<std::size_t>(t.l)]})
      streams.push_back(f);
  std::sort(streams.begin(), streams.end());
  streams.erase(std::unique(streams.begin(), streams.end()), streams.end());
  // Each thread sums a fixed (static) set of blocks into its own row; the rows are added in thread
  // order, so a given thread count always gives the same result.
  std::vector<std::vector<double>> per_thread(static_cast<std::size_t>(omp_get_max_threads()),
                                              std::vector<double>(triangles.size(), 0.0));
#pragma omp parallel
  {
    std::vector<double>& sums = per_thread[static_cast<std::size_t>(omp_get_thread_num())];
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
      for (const Tile& tile : tiles) {
        const std::size_t np = tile.pairs.size(), nt = tile.thirds.size();
        const T* first[kPairs];
        for (std::size_t p = 0; p < np; ++p)
          first[p] = a[static_cast<std::size_t>(tile.pairs[p].first)] + start;
        const T* second = b[static_cast<std::size_t>(tile.pairs.front().second)] + start;
        // Thirds in near-equal groups of at most kThirds (7 as 4 + 3, not 6 + 1: a group of one
        // third needs nearly as many loads as multiply-adds).
        const std::size_t n_groups = (nt + kThirds - 1) / kThirds;
        for (std::size_t g = 0, m = 0; g < n_groups; ++g) {
          const std::size_t nm = (nt - m) / (n_groups - g);
          const T* third[kThirds];
          for (std::size_t k = 0; k < nm; ++k)
            third[k] = c[static_cast<std::size_t>(tile.thirds[m + k])] + start;
          kernel[np - 1][nm - 1](first, second, third, count, block_sums.data() + m, nt);
          m += nm;
        }
        for (const auto& [t, slot] : tile.slots) sums[t] += block_sums[slot];
      }
    }
  }
  std::vector<double> sums(triangles.size(), 0.0);
  for (const auto& row : per_thread)
    for (std::size_t t = 0; t < sums.size(); ++t) sums[t] += row[t];
  return sums;
}

template std::vector<double> triangle_sums<float>(const std::vector<const float*>&,
                                                  const std::vector<const float*>&,
                                                  const std::vector<const float*>&, std::size_t,
                                                  const std::vector<Triangle>&);
template std::vector<double> triangle_sums<double>(const std::vector<const double*>&,
                                                   const std::vector<const double*>&,
                                                   const std::vector<const double*>&, std::size_t,
                                                   const std::vector<Triangle>&);

}  // namespace bispec
