// Shell groups (docs/conventions.md: Performance options --memory-budget, triangles/shell_groups.hpp): the passes cover every
// triangle once with at most 3 groups of bins held, and the grouped counts, effective triangles and
// bispectrum sums equal the all-at-once ones exactly (each triangle's sum is accumulated the same way
// whatever else is held), at 1, 2 and 3 ranks.
#include <gtest/gtest.h>

#include <set>

#include "bispec/core/error.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/multipoles.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/ics/initial_field.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/triangles/shell_groups.hpp"
#include "bispec/theory/linear_power.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

TEST(ShellGroups, PassesCoverEveryTriangleOnceWithAtMostThreeGroups) {
  const Binning binning = make_binning(96, 1000.0, 3, 0, 0, false);
  const std::vector<Triangle> triangles = make_triangles(binning, true);
  for (const int size : {1, 2, 3, 4, binning.n_bispec}) {
    const std::vector<GroupPass> passes = group_passes(triangles, binning.n_bispec, size);
    std::vector<int> seen(triangles.size(), 0);
    for (const GroupPass& pass : passes) {
      EXPECT_LE(pass.bins.size(), static_cast<std::size_t>(3 * size));
      const std::set<int> bins(pass.bins.begin(), pass.bins.end());
      for (const std::size_t t : pass.triangles) {
        ++seen[t];
        EXPECT_TRUE(bins.count(triangles[t].i) && bins.count(triangles[t].j) && bins.count(triangles[t].l));
      }
    }
    for (const int s : seen) EXPECT_EQ(s, 1);
    if (size >= binning.n_bispec) {
      EXPECT_EQ(passes.size(), 1u);
      EXPECT_EQ(shell_builds(passes, 1), static_cast<std::size_t>(binning.n_bispec));
    } else {
      EXPECT_GT(shell_builds(passes, 1), static_cast<std::size_t>(binning.n_bispec));
    }
  }
}

TEST(ShellGroups, GroupedSumsEqualTheAllAtOnceSums) {
  const int n = 48;
  const double box = 1000.0;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  const Binning binning = make_binning(n, box, 2, 0, 0, false);
  const std::vector<Triangle> triangles = make_triangles(binning, true);
  const ShellModes shells = collect_shell_modes(layout, binning);
  const LinearPower power{CosmologyParams{}};
  SlabField<double> delta =
      primordial_potential_modes(layout, box, 3, 500.0, PrimordialTemplate::local, power, MPI_COMM_WORLD);
  apply_poisson_factor(delta, box, power, 0.0);

  const TriangleGeometry all = compute_triangle_geometry(layout, binning, shells, triangles, MPI_COMM_WORLD);
  const TriangleGeometry grouped = compute_triangle_geometry(layout, binning, shells, triangles, MPI_COMM_WORLD, 2);
  EXPECT_EQ(all.ntri, grouped.ntri);
  EXPECT_EQ(all.k1_eff, grouped.k1_eff);
  EXPECT_EQ(all.k3_eff, grouped.k3_eff);
  EXPECT_EQ(all.cos12_eff, grouped.cos12_eff);
  for (const Precision precision : {Precision::Single, Precision::Double}) {
    const std::vector<double> once =
        bispectrum_mode_sums(delta, binning, shells, triangles, precision, MPI_COMM_WORLD);
    for (const int size : {1, 3}) {
      const std::vector<double> in_groups =
          bispectrum_mode_sums(delta, binning, shells, triangles, precision, MPI_COMM_WORLD, size);
      EXPECT_EQ(once, in_groups) << "group size " << size;
    }
  }
}

// The multipoles' products (docs/conventions.md: Redshift space) are summed family by family in one
// pass (weight_families: B with the L_2 products, then the L_4 products), all together with shell
// groups, and each product alone: the same bits every way.
TEST(ShellGroups, MultipoleProductsByWeightFamilyEqualEachProductAlone) {
  const int n = 32;
  const double box = 1000.0;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  const Binning binning = make_binning(n, box, 2, 0, 0, false);
  const std::vector<Triangle> triangles = make_triangles(binning, true);
  const ShellModes shells = collect_shell_modes(layout, binning);
  const LinearPower power{CosmologyParams{}};
  SlabField<double> delta =
      primordial_potential_modes(layout, box, 5, 500.0, PrimordialTemplate::local, power, MPI_COMM_WORLD);
  apply_poisson_factor(delta, box, power, 0.0);
  const Leg plain{&delta, ModeWeight()};
  std::vector<LegTriple> products = {{plain, plain, plain}};
  for (const LegTriple& p : multipole_products(delta, 2, bispectrum_multipoles({0, 2, 4}))) products.push_back(p);
  ASSERT_EQ(products.size(), 7u);
  const std::vector<std::vector<std::size_t>> families = weight_families(products);
  ASSERT_EQ(families.size(), 2u);
  EXPECT_EQ(families[0], (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(families[1], (std::vector<std::size_t>{4, 5, 6}));
  const std::vector<std::vector<double>> by_family = bispectrum_mode_sums(
      products, layout, binning, shells, triangles, Precision::Single, MPI_COMM_WORLD);
  const std::vector<std::vector<double>> in_groups = bispectrum_mode_sums(
      products, layout, binning, shells, triangles, Precision::Single, MPI_COMM_WORLD, 3);
  ASSERT_EQ(by_family.size(), products.size());
  for (std::size_t p = 0; p < products.size(); ++p) {
    const std::vector<double> alone = bispectrum_mode_sums({products[p]}, layout, binning, shells, triangles,
                                                           Precision::Single, MPI_COMM_WORLD).front();
    EXPECT_EQ(by_family[p], alone) << "product " << p;
    EXPECT_EQ(in_groups[p], alone) << "product " << p << " with shell groups";
  }
}

// Cell folding is only for legs whose fields depend on |n| alone: a density leg or an anisotropic
// weight is refused before anything is built, and the folding must be made for the layout the
// shell transform leaves its fields in (PencilLayout).
TEST(ShellGroups, FoldedCacheRefusesLegsThatAreNotIsotropic) {
  const int n = 16;
  const SlabLayout layout = make_slab_layout(n, MPI_COMM_WORLD);
  const Binning binning = make_binning(n, 100.0, 2, 0, 0, false);
  const ShellModes shells = collect_shell_modes(layout, binning);
  const PrunedShellFft<double> fft(layout, MPI_COMM_WORLD, shells.band);
  const CellFolding folding(fft.output_layout());
  ShellFieldCache<double> cache(layout, fft, shells, &folding);
  SlabField<double> delta(layout);
  const ModeWeight mu = ModeWeight::anisotropic("nz^2", [](const ModeVector& m) { return double(m.nz * m.nz); });
  EXPECT_TRUE((Leg{nullptr, ModeWeight::k()}).isotropic());
  EXPECT_FALSE((Leg{&delta, ModeWeight()}).isotropic());
  EXPECT_FALSE((Leg{nullptr, mu}).isotropic());
  EXPECT_FALSE((Leg{nullptr, ModeWeight::k() * mu}).isotropic());
  EXPECT_THROW(cache.require({Leg{&delta, ModeWeight()}}, {0, 1}), Error);
  EXPECT_THROW(cache.require({Leg{nullptr, mu}}, {0, 1}), Error);
  EXPECT_NO_THROW(cache.require({Leg{nullptr, ModeWeight::k()}}, {0, 1}));
  EXPECT_NE(cache.pointers(Leg{nullptr, ModeWeight::k()}, binning.n_bispec)[1], nullptr);
  // With one rank the transform leaves x-slabs, with several y-slabs: a folding made for the
  // other kind of rows does not fit its fields.
  const CellFolding other(testing::size_of(MPI_COMM_WORLD) == 1 ? PencilLayout::y_slabs(layout)
                                                                 : PencilLayout::y_slabs(make_slab_layout(n, MPI_COMM_SELF)));
  EXPECT_THROW(ShellFieldCache<double>(layout, fft, shells, &other), Error);
}

}  // namespace
}  // namespace bispec
