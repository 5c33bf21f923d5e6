// The tree level averaged over the bins' fundamental triangles (theory/binned_tree_level.hpp) against a
// direct sum: every pair of integer modes (q1, q2) with q3 = −q1 − q2 in the bins of a triangle, B0 and
// B112 of each fundamental triangle from their closed forms (curvature_bispectrum, and
// TreeLevelModel::gravitational with F2 of the angle), averaged. The separable terms, the shell
// products and the kernel are all bypassed by the reference.
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/theory/binned_tree_level.hpp"
#include "bispec/theory/run_theory.hpp"
#include "bispec/theory/tree_level.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

struct DirectAverage {
  std::vector<double> b0, b112;
  std::vector<std::int64_t> count;
};

// B0 = M1 M2 M3 B_Φ (paper eq. 8) with B_Φ in its closed form, on every fundamental triangle: the
// triangles are first counted per (|q1|², |q2|², |q3|²), then each distinct one is evaluated once.
DirectAverage direct_average(const LinearPower& power, double redshift, double fnl, PrimordialTemplate shape,
                             const Binning& binning, const std::vector<Triangle>& triangles) {
  struct Mode {
    int x, y, z;
    std::int64_t n2;
  };
  const int reach = static_cast<int>(std::ceil(binning.hi(binning.n_bispec - 1)));
  const std::int64_t n2_max = 3 * reach * reach;
  std::vector<int> bin_of(static_cast<std::size_t>(4 * n2_max + 1), -1);
  for (std::int64_t n2 = 1; n2 <= 4 * n2_max; ++n2) bin_of[static_cast<std::size_t>(n2)] = binning.bin_of(n2);
  std::vector<std::vector<Mode>> shells(static_cast<std::size_t>(binning.n_bispec));
  for (int x = -reach; x <= reach; ++x)
    for (int y = -reach; y <= reach; ++y)
      for (int z = -reach; z <= reach; ++z) {
        const std::int64_t n2 = x * x + y * y + z * z;
        const int b = n2 > 0 ? bin_of[static_cast<std::size_t>(n2)] : -1;
        if (b >= 0 && b < binning.n_bispec) shells[static_cast<std::size_t>(b)].push_back({x, y, z, n2});
      }
  const double kf = binning.kf();
  const auto k_of = [kf](std::int64_t n2) { return std::sqrt(static_cast<double>(n2)) * kf; };
  const TreeLevelModel gravity(power, redshift, 0.0);
  DirectAverage out{std::vector<double>(triangles.size(), 0.0), std::vector<double>(triangles.size(), 0.0),
                    std::vector<std::int64_t>(triangles.size(), 0)};
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    std::map<std::array<std::int64_t, 3>, std::int64_t> sides;
    for (const Mode& a : shells[static_cast<std::size_t>(tri.i)])
      for (const Mode& b : shells[static_cast<std::size_t>(tri.j)]) {
        const int x = -a.x - b.x, y = -a.y - b.y, z = -a.z - b.z;
        const std::int64_t n2 = x * x + y * y + z * z;
        if (n2 > 0 && bin_of[static_cast<std::size_t>(n2)] == tri.l) ++sides[{a.n2, b.n2, n2}];
      }
    for (const auto& [n2, count] : sides) {
      const double k1 = k_of(n2[0]), k2 = k_of(n2[1]), k3 = k_of(n2[2]);
      const double b_phi = curvature_bispectrum(shape, fnl, power.primordial_power(k1),
                                                power.primordial_power(k2), power.primordial_power(k3));
      out.b0[t] += static_cast<double>(count) * power.poisson_factor(k1, redshift) *
                   power.poisson_factor(k2, redshift) * power.poisson_factor(k3, redshift) * b_phi;
      out.b112[t] += static_cast<double>(count) * gravity.gravitational({k1, k2, k3});
      out.count[t] += count;
    }
    if (out.count[t] > 0) {
      out.b0[t] /= static_cast<double>(out.count[t]);
      out.b112[t] /= static_cast<double>(out.count[t]);
    }
  }
  return out;
}

TEST(BinnedTreeLevel, EqualsTheDirectAverageOverFundamentalTriangles) {
  const LinearPower power{CosmologyParams{}};
  const double z = 0.5, fnl = 37.0;
  // Seven bins of 1.5 k_f from 0.75 k_f in a 400 Mpc/h box: the first bins, where B0 varies most
  // across a bin, and open triples as well as closed ones.
  const Binning binning =
      make_binning(64, 400.0, 1.5, 0.75 * 2 * M_PI / 400.0, 11.25 * 2 * M_PI / 400.0, false);
  ASSERT_EQ(binning.n_bispec, 7);
  std::vector<Triangle> triangles = make_triangles(binning, true);
  for (const PrimordialTemplate shape :
       {PrimordialTemplate::local, PrimordialTemplate::equilateral, PrimordialTemplate::orthogonal}) {
    SCOPED_TRACE(to_string(shape));
    const TreeLevelModel model(power, z, fnl, shape);
    const BinnedTreeLevel fft =
        bin_averaged_tree_level(power, z, fnl, shape, binning, triangles, MPI_COMM_WORLD);
    const DirectAverage direct = direct_average(power, z, fnl, shape, binning, triangles);
    ASSERT_EQ(fft.B0.size(), triangles.size());
    ASSERT_EQ(fft.B112.size(), triangles.size());
    int compared = 0;
    double largest_shift = 0;  // of the bin average from B0 at the bins' centres
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (direct.count[t] == 0) continue;
      const Triangle& tri = triangles[t];
      EXPECT_NEAR(fft.B0[t] / direct.b0[t], 1.0, 1e-10) << tri.i << " " << tri.j << " " << tri.l;
      EXPECT_NEAR(fft.B112[t] / direct.b112[t], 1.0, 1e-10) << tri.i << " " << tri.j << " " << tri.l;
      const TriangleSides centre{binning.center(tri.i) * binning.kf(), binning.center(tri.j) * binning.kf(),
                                 binning.center(tri.l) * binning.kf()};
      if (tri.closed)
        largest_shift = std::max(largest_shift, std::abs(direct.b0[t] / model.primordial(centre) - 1));
      ++compared;
    }
    EXPECT_GT(compared, 40);
    // The average is not B0 at one triangle: in these bins it differs by far more than round-off.
    EXPECT_GT(largest_shift, 0.05);
  }
  // Shell groups (a budget of 3 MB over the ranks holds 3 groups of one or two of the 7 bins, where
  // all 7 need about 4.6 MB) give the same averages, and a budget below one bin per group is refused.
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const BinnedTreeLevel grouped = bin_averaged_tree_level(power, z, fnl, PrimordialTemplate::equilateral,
                                                          binning, triangles, MPI_COMM_WORLD, 3e6 / ranks);
  const BinnedTreeLevel whole = bin_averaged_tree_level(power, z, fnl, PrimordialTemplate::equilateral,
                                                        binning, triangles, MPI_COMM_WORLD);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!std::isfinite(whole.B112[t])) continue;
    EXPECT_NEAR(grouped.B0[t], whole.B0[t], 1e-12 * std::abs(whole.B0[t]));
    EXPECT_NEAR(grouped.B112[t], whole.B112[t], 1e-12 * std::abs(whole.B112[t]));
  }
  EXPECT_THROW(bin_averaged_tree_level(power, z, fnl, PrimordialTemplate::equilateral, binning, triangles,
                                       MPI_COMM_WORLD, 1e3),
               Error);
  // At fNL = 0 no primordial term is summed, and B112 is the same.
  const BinnedTreeLevel gaussian =
      bin_averaged_tree_level(power, z, 0.0, PrimordialTemplate::local, binning, triangles, MPI_COMM_WORLD);
  const DirectAverage direct = direct_average(power, z, 0.0, PrimordialTemplate::local, binning, triangles);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (direct.count[t] == 0) continue;
    EXPECT_EQ(gaussian.B0[t], 0.0);
    EXPECT_NEAR(gaussian.B112[t] / direct.b112[t], 1.0, 1e-10);
  }
}

// Through the command: `theory bispectrum --from MEAS.h5 --bin-average` takes the bins of the file
// (its box_size, dk, kmin and kmax, and the rows' bin triples) and its template, and its B0_bin,
// B112_bin and B_tree_bin columns equal the direct averages over the same bins.
TEST(BinnedTreeLevel, TheoryFromAMeasurementAveragesOverItsOwnBins) {
  const std::string dir = testing::shared_temp_dir("bispec_binned_b0", MPI_COMM_WORLD);
  ASSERT_FALSE(dir.empty());
  IcsParams ics;
  ics.particles = 32;
  ics.box = 500.0;
  ics.seed = 3;
  ics.fnl = 50.0;
  ics.fnl_template = PrimordialTemplate::orthogonal;
  ics.redshift = 1.0;
  ics.output = dir + "/snap";
  ics.mesh_out = dir + "/lin.h5";
  ics.quiet = true;
  ics.threads = 1;
  run_ics(ics, MPI_COMM_WORLD);
  MeasureParams m;
  m.input = ics.mesh_out;
  m.dk = 1.5;
  m.kmax = 9.0 * 2 * M_PI / ics.box;
  m.quiet = true;
  m.threads = 1;
  m.output = dir + "/bk.h5";
  run_measure(m, MPI_COMM_WORLD);
  TheoryParams t;
  t.action = TheoryAction::bispectrum;
  t.from = m.output;
  t.bin_average = true;
  t.output = dir + "/theory.h5";
  t.quiet = true;
  run_theory(t, MPI_COMM_WORLD);
  if (testing::rank_of(MPI_COMM_WORLD) == 0) {
    const h5::Id file = h5::open_file(t.output);
    const h5::Id group = h5::open_group(file.get(), "bispectrum", t.output);
    const std::vector<double> b0_bin = h5::read_dataset_1d<double>(group.get(), "B0_bin", t.output),
                              b112_bin = h5::read_dataset_1d<double>(group.get(), "B112_bin", t.output),
                              tree_bin = h5::read_dataset_1d<double>(group.get(), "B_tree_bin", t.output);
    const std::vector<long long> i1 = h5::read_dataset_1d<long long>(group.get(), "i1", t.output),
                                 i2 = h5::read_dataset_1d<long long>(group.get(), "i2", t.output),
                                 i3 = h5::read_dataset_1d<long long>(group.get(), "i3", t.output);
    // The same bins built from the measurement's settings: edges from Δk/2 in steps of 1.5 k_f.
    const Binning binning = make_binning(32, ics.box, m.dk, 0, m.kmax, false);
    std::vector<Triangle> rows;
    for (std::size_t r = 0; r < i1.size(); ++r)
      rows.push_back({static_cast<int>(i1[r]), static_cast<int>(i2[r]), static_cast<int>(i3[r]), true});
    const LinearPower power{CosmologyParams{}};
    const DirectAverage direct =
        direct_average(power, *ics.redshift, ics.fnl, ics.fnl_template, binning, rows);
    ASSERT_GT(rows.size(), 20u);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (direct.count[r] == 0) {
        EXPECT_TRUE(std::isnan(b0_bin[r]) && std::isnan(b112_bin[r]) && std::isnan(tree_bin[r]));
        continue;
      }
      EXPECT_NEAR(b0_bin[r] / direct.b0[r], 1.0, 1e-10) << i1[r] << " " << i2[r] << " " << i3[r];
      EXPECT_NEAR(b112_bin[r] / direct.b112[r], 1.0, 1e-10) << i1[r] << " " << i2[r] << " " << i3[r];
      EXPECT_NEAR(tree_bin[r] / (direct.b0[r] + direct.b112[r]), 1.0, 1e-10);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (testing::rank_of(MPI_COMM_WORLD) == 0) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bispec
