// The triangle-sum kernel on random fields: against a brute-force double sum, and summed in pieces
// (TriangleSums::add, as the shell cache sums fields made real a chunk of rows at a time) against
// one call over the whole, to the bit when the pieces are whole kernel blocks, and several products
// summed in one sweep against each summed alone, to the bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "bispec/triangles/triangle_sums.hpp"

namespace bispec {
namespace {

struct RandomFields {
  std::vector<std::vector<float>> values;
  std::vector<const float*> pointers;
  std::vector<Triangle> triangles;
  RandomFields(int bins, std::size_t length, unsigned seed = 11) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> normal;
    values.assign(static_cast<std::size_t>(bins), std::vector<float>(length));
    for (auto& v : values)
      for (float& x : v) x = normal(rng);
    for (const auto& v : values) pointers.push_back(v.data());
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j <= i; ++j)
        for (int l = i - j; l <= i; ++l)
          if (l >= 0 && l <= j) triangles.push_back({l, j, i});
  }
};

TEST(TriangleSums, MatchBruteForce) {
  const std::size_t length = 3 * triangle_sum_block() + 37;  // a short last block and SIMD step
  const RandomFields f(6, length);
  const std::vector<double> sums = triangle_sums(f.pointers, f.pointers, f.pointers, length, f.triangles);
  ASSERT_EQ(sums.size(), f.triangles.size());
  for (std::size_t t = 0; t < f.triangles.size(); ++t) {
    const Triangle& tri = f.triangles[t];
    double direct = 0, scale = 0;
    for (std::size_t x = 0; x < length; ++x) {
      const double p = double(f.values[static_cast<std::size_t>(tri.i)][x]) * f.values[static_cast<std::size_t>(tri.j)][x] *
                       f.values[static_cast<std::size_t>(tri.l)][x];
      direct += p;
      scale += std::abs(p);
    }
    EXPECT_NEAR(sums[t], direct, 1e-5 * scale) << "triangle " << tri.i << "," << tri.j << "," << tri.l;
  }
}

TEST(TriangleSums, PiecesOfWholeBlocksGiveTheBitsOfOneSum) {
  const std::size_t block = triangle_sum_block(), length = 5 * block + 100;
  const RandomFields f(7, length);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<double> whole = triangle_sums(f.pointers, f.pointers, f.pointers, length, f.triangles);
  const TriangleSums<float> kernel(f.triangles);
  std::vector<double> pieces(f.triangles.size(), 0.0);
  std::size_t at = 0;
  for (const std::size_t piece : {2 * block, block, length - 3 * block}) {
    std::vector<const float*> shifted = f.pointers;
    for (const float*& p : shifted) p += at;
    kernel.add(shifted, shifted, shifted, piece, pieces);
    at += piece;
  }
  omp_set_num_threads(threads);
  for (std::size_t t = 0; t < whole.size(); ++t) EXPECT_EQ(pieces[t], whole[t]) << "triangle " << t;
}

TEST(TriangleSums, ProductsInOneSweepGiveTheBitsOfEachAlone) {
  // Three "weights" of the same bins (different random fields), as the multipoles' legs: the
  // unweighted product and one weighted leg at each place, summed together and one by one.
  const std::size_t length = 3 * triangle_sum_block() + 37;
  const RandomFields plain(6, length), weighted(6, length, 12), other(7, length, 13);
  std::vector<const float*> second(other.pointers.begin(), other.pointers.begin() + 6);
  const std::vector<Triangle>& triangles = plain.triangles;
  using Product = TriangleSums<float>::Product;
  const std::vector<Product> products = {{plain.pointers, plain.pointers, plain.pointers},
                                         {weighted.pointers, plain.pointers, plain.pointers},
                                         {plain.pointers, second, plain.pointers},
                                         {plain.pointers, plain.pointers, weighted.pointers}};
  for (const int threads : {1, 2}) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    const TriangleSums<float> kernel(triangles);
    std::vector<std::vector<double>> together(products.size(), std::vector<double>(triangles.size(), 1.5));
    std::vector<std::vector<double>*> into;
    for (auto& sums : together) into.push_back(&sums);
    kernel.add(products, length, into);
    for (std::size_t p = 0; p < products.size(); ++p) {
      std::vector<double> alone(triangles.size(), 1.5);
      kernel.add(products[p].a, products[p].b, products[p].c, length, alone);
      for (std::size_t t = 0; t < triangles.size(); ++t)
        EXPECT_EQ(together[p][t], alone[t]) << "product " << p << ", triangle " << t << ", " << threads << " threads";
    }
    omp_set_num_threads(before);
  }
}

}  // namespace
}  // namespace bispec
