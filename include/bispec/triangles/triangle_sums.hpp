#pragma once
// The estimator's inner loop: for every triangle (i, j, l), the local sum over the mesh of the
// product of three shell fields, Σ_x A_i(x) B_j(x) C_l(x). By the convolution theorem this is N^3
// times the sum over closed triples of modes (docs/conventions.md: Estimators), so one pass over the mesh gives every
// triangle bin at once. Sums are local to the rank; callers reduce them.
#include <cstddef>
#include <memory>
#include <vector>

#include "bispec/shells/binning.hpp"

namespace bispec {

// `a`, `b`, `c` hold one pointer per bin to `length` contiguous values (a real-space slab, with
// zeroed padding). Accumulates in double whatever T is.
template <class T>
std::vector<double> triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                  const std::vector<const T*>& c, std::size_t length,
                                  const std::vector<Triangle>& triangles);

// The kernel's cache block: a sum split into pieces whose lengths are multiples of it, added by
// TriangleSums::add one after the other, has the bits of one call over the whole (with one thread).
std::size_t triangle_sum_block();

// The same sums over a slab that comes in pieces: the register tiles of the triangles are made once.
template <class T>
class TriangleSums {
 public:
  explicit TriangleSums(const std::vector<Triangle>& triangles);
  ~TriangleSums();
  TriangleSums(const TriangleSums&) = delete;
  TriangleSums& operator=(const TriangleSums&) = delete;
  // The per-bin fields of the three legs of one product.
  struct Product {
    std::vector<const T*> a, b, c;
  };
  // sums[t] += the sum of triangle t over `length` values (sums has one entry per triangle).
  void add(const std::vector<const T*>& a, const std::vector<const T*>& b, const std::vector<const T*>& c,
           std::size_t length, std::vector<double>& sums) const;
  // The same for several products in one sweep over the values, *sums[p] for products[p]: each
  // product's sums have the bits of its own add() (the products share the loads of each block).
  void add(const std::vector<Product>& products, std::size_t length,
           const std::vector<std::vector<double>*>& sums) const;

 private:
  struct Tiles;
  std::vector<Triangle> triangles_;
  std::unique_ptr<Tiles> tiles_;
};

}  // namespace bispec
