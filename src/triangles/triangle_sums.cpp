#include "bispec/triangles/triangle_sums.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace bispec {

namespace {
// Elements per cache block: the product buffer plus one block of each field stays in L1/L2 while
// every triangle that shares a pair (i, j) reuses it.
constexpr std::size_t kBlock = 2048;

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

template <class T>
std::vector<double> triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                  const std::vector<const T*>& c, std::size_t length,
                                  const std::vector<Triangle>& triangles) {
  std::vector<double> sums(triangles.size(), 0.0);
  const std::vector<PairGroup> groups = group_by_pair(triangles);
  alignas(64) T product[kBlock];
  for (std::size_t start = 0; start < length; start += kBlock) {
    const std::size_t count = std::min(kBlock, length - start);
    for (const PairGroup& g : groups) {
      const T* ai = a[static_cast<std::size_t>(g.i)] + start;
      const T* bj = b[static_cast<std::size_t>(g.j)] + start;
#pragma omp simd
      for (std::size_t x = 0; x < count; ++x) product[x] = ai[x] * bj[x];
      for (std::size_t k = 0; k < g.l.size(); ++k) {
        const T* cl = c[static_cast<std::size_t>(g.l[k])] + start;
        double s = 0.0;
#pragma omp simd reduction(+ : s)
        for (std::size_t x = 0; x < count; ++x) s += static_cast<double>(product[x]) * static_cast<double>(cl[x]);
        sums[g.t[k]] += s;
      }
    }
  }
  return sums;
}

template std::vector<double> triangle_sums<float>(const std::vector<const float*>&, const std::vector<const float*>&,
                                                  const std::vector<const float*>&, std::size_t,
                                                  const std::vector<Triangle>&);
template std::vector<double> triangle_sums<double>(const std::vector<const double*>&,
                                                   const std::vector<const double*>&,
                                                   const std::vector<const double*>&, std::size_t,
                                                   const std::vector<Triangle>&);

}  // namespace bispec
