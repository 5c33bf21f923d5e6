// The triangle-sum kernel as it was before the 2-D register blocking, kept so that
// bench_kernels compares both in one run.
#include <omp.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "bispec/shells/binning.hpp"

namespace bispec_bench {
using bispec::Triangle;

namespace {
// Elements per cache block: the product buffer plus one block of each field stays in L1/L2 while
// every triangle that shares a pair (i, j) reuses it.
constexpr std::size_t kBlock = 2048;
// Elements per partial sum in the fields' own precision (16 SIMD lanes x 16 terms each).
constexpr std::size_t kChunk = 256;

struct PairGroup {
  int i, j;
  std::vector<int> l;         // third bins
  std::vector<std::size_t> t;  // triangle indices
};

std::vector<PairGroup> group_by_pair(const std::vector<Triangle>& triangles) {
  std::map<std::pair<int, int>, std::size_t> where;
  std::vector<PairGroup> groups;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto key = std::make_pair(triangles[t].i, triangles[t].j);
    auto it = where.find(key);
    if (it == where.end()) {
      it = where.emplace(key, groups.size()).first;
      groups.push_back({key.first, key.second, {}, {}});
    }
    groups[it->second].l.push_back(triangles[t].l);
    groups[it->second].t.push_back(t);
  }
  return groups;
}
}  // namespace

// Σ_x p[x] c_m[x] for M third fields at once: p is loaded once per M multiply-adds. Partial sums
// run in T over chunks short enough that their rounding stays at the level of the shell fields'
// own, and are then added in double.
template <class T, int M>
void dot_block(const T* p, const T* const* c, std::size_t count, double* out) {
  for (std::size_t chunk = 0; chunk < count; chunk += kChunk) {
    const std::size_t end = std::min(count, chunk + kChunk);
    T partial[M] = {};
    if constexpr (M == 4) {
      T s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      const T *c0 = c[0], *c1 = c[1], *c2 = c[2], *c3 = c[3];
#pragma omp simd reduction(+ : s0, s1, s2, s3)
      for (std::size_t x = chunk; x < end; ++x) {
        s0 += p[x] * c0[x];
        s1 += p[x] * c1[x];
        s2 += p[x] * c2[x];
        s3 += p[x] * c3[x];
      }
      partial[0] = s0, partial[1] = s1, partial[2] = s2, partial[3] = s3;
    } else {
      for (int m = 0; m < M; ++m) {
        T s = 0;
        const T* cm = c[m];
#pragma omp simd reduction(+ : s)
        for (std::size_t x = chunk; x < end; ++x) s += p[x] * cm[x];
        partial[m] = s;
      }
    }
    for (int m = 0; m < M; ++m) out[m] += static_cast<double>(partial[m]);
  }
}

template <class T>
std::vector<double> reference_triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                            const std::vector<const T*>& c, std::size_t length,
                                            const std::vector<Triangle>& triangles) {
  const std::vector<PairGroup> groups = group_by_pair(triangles);
  const std::size_t n_blocks = (length + kBlock - 1) / kBlock;
  // Each thread sums a fixed (static) set of blocks into its own row; the rows are added in thread
  // order, so a given thread count always gives the same result.
  std::vector<std::vector<double>> per_thread(static_cast<std::size_t>(omp_get_max_threads()),
                                              std::vector<double>(triangles.size(), 0.0));
#pragma omp parallel
  {
    std::vector<double>& sums = per_thread[static_cast<std::size_t>(omp_get_thread_num())];
    alignas(64) T product[kBlock];
#pragma omp for schedule(static)
    for (std::size_t block = 0; block < n_blocks; ++block) {
      const std::size_t start = block * kBlock;
      const std::size_t count = std::min(kBlock, length - start);
      for (const PairGroup& g : groups) {
        const T* ai = a[static_cast<std::size_t>(g.i)] + start;
        const T* bj = b[static_cast<std::size_t>(g.j)] + start;
#pragma omp simd
        for (std::size_t x = 0; x < count; ++x) product[x] = ai[x] * bj[x];
        std::size_t k = 0;
        for (; k + 4 <= g.l.size(); k += 4) {
          const T* third[4];
          double block_sums[4] = {0, 0, 0, 0};
          for (int m = 0; m < 4; ++m) third[m] = c[static_cast<std::size_t>(g.l[k + m])] + start;
          dot_block<T, 4>(product, third, count, block_sums);
          for (int m = 0; m < 4; ++m) sums[g.t[k + m]] += block_sums[m];
        }
        for (; k < g.l.size(); ++k) {
          const T* third = c[static_cast<std::size_t>(g.l[k])] + start;
          double block_sum = 0;
          dot_block<T, 1>(product, &third, count, &block_sum);
          sums[g.t[k]] += block_sum;
        }
      }
    }
  }
  std::vector<double> sums(triangles.size(), 0.0);
  for (const auto& row : per_thread)
    for (std::size_t t = 0; t < sums.size(); ++t) sums[t] += row[t];
  return sums;
}

template std::vector<double> reference_triangle_sums<float>(const std::vector<const float*>&,
                                                            const std::vector<const float*>&,
                                                            const std::vector<const float*>&, std::size_t,
                                                            const std::vector<Triangle>&);
template std::vector<double> reference_triangle_sums<double>(const std::vector<const double*>&,
                                                             const std::vector<const double*>&,
                                                             const std::vector<const double*>&, std::size_t,
                                                             const std::vector<Triangle>&);

}  // namespace bispec_bench
