// The shell grid sized by kmax (docs/conventions.md: Shells): the same snapshot, CIC-assigned with
// interlacing on a 32^3 mesh, measured with the shell stages on the mesh (--shell-grid full) and on
// the smallest exact grid (auto) gives the same B, N_tri and effective triangle, for a kmax whose
// grid is odd (27^3) and one whose grid is even (20^3). The mode copy between the N- and M-slabs
// crosses ranks at 2 and 3 ranks (27 = 9 + 9 + 9 planes, 20 = 7 + 7 + 6 against 11 + 11 + 10).
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bispec/example/demo_snapshot.hpp"
#include "bispec/output/geometry_cache.hpp"
#include "bispec/estimate/multipoles.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/shells/shell_grid.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

constexpr int kMesh = 32;
constexpr double kBox = 400.0;
constexpr double kPi = 3.14159265358979323846;

class ShellGrid : public testing::SharedTempDirTest {
 protected:
  ShellGrid() : SharedTempDirTest("bispec_shell_grid") {}
  void SetUp() override {
    SharedTempDirTest::SetUp();
    DemoSnapshotSpec spec;
    spec.particles_per_side = kMesh;
    spec.box = kBox;
    write_demo_snapshot(path("demo"), spec, comm_);
    MPI_Barrier(comm_);
  }
  // Shells of width k_f from k_f/2, up to kmax_f k_f.
  MeasureParams params(double kmax_f, ShellGridChoice grid, Precision precision) const {
    MeasureParams p;
    p.input = path("demo.hdf5");
    p.ngrid = kMesh;
    p.mas = MassAssignment::CIC;
    p.interlace = true;
    p.dk = 1;
    p.kmax = kmax_f * 2 * kPi / kBox;
    p.open_triangles = true;
    p.quiet = true;
    p.cache_dir = "none";
    p.shell_grid = grid;
    p.precision = precision;
    return p;
  }
  // The reduced run against the full one: P untouched (both from the mesh), N_tri exact, the effective
  // triangle to double round-off, B within `b_tolerance` of the largest |B| (float round-off of the
  // shell fields: single precision sums of products of differently rounded FFTs).
  void expect_same(const Measurement& reduced, const Measurement& full, double b_tolerance) const {
    ASSERT_EQ(reduced.power().size(), full.power().size());
    for (std::size_t b = 0; b < full.power().size(); ++b) EXPECT_EQ(reduced.power().P[b], full.power().P[b]) << b;
    ASSERT_EQ(reduced.bispectrum().size(), full.bispectrum().size());
    ASSERT_GT(full.bispectrum().size(), 20u);
    double largest = 0;
    for (const double b : full.bispectrum().B) largest = std::max(largest, std::abs(b));
    ASSERT_GT(largest, 0);
    for (std::size_t t = 0; t < full.bispectrum().size(); ++t) {
      const auto& r = reduced.bispectrum();
      const auto& f = full.bispectrum();
      ASSERT_EQ(r.i1[t], f.i1[t]);
      ASSERT_EQ(r.i3[t], f.i3[t]);
      EXPECT_EQ(r.ntri[t], f.ntri[t]) << "triangle " << t;
      EXPECT_NEAR(r.k1_eff[t], f.k1_eff[t], 1e-12 * f.k1_eff[t]) << "triangle " << t;
      EXPECT_NEAR(r.k2_eff[t], f.k2_eff[t], 1e-12 * f.k2_eff[t]) << "triangle " << t;
      EXPECT_NEAR(r.k3_eff[t], f.k3_eff[t], 1e-12 * f.k3_eff[t]) << "triangle " << t;
      EXPECT_NEAR(r.cos12_eff[t], f.cos12_eff[t], 1e-12) << "triangle " << t;
      EXPECT_NEAR(r.B[t], f.B[t], b_tolerance * largest)
          << "triangle " << t << " (" << f.i1[t] << ", " << f.i2[t] << ", " << f.i3[t] << ")";
      EXPECT_NEAR(r.var_gauss[t], f.var_gauss[t], 1e-12 * f.var_gauss[t]) << "triangle " << t;
    }
  }
  void check(double kmax_f, int expected_grid) {
    for (const Precision precision : {Precision::Single, Precision::Double}) {
      const Measurement full = run_measure(params(kmax_f, ShellGridChoice::Full, precision), comm_);
      const Measurement reduced = run_measure(params(kmax_f, ShellGridChoice::Auto, precision), comm_);
      EXPECT_EQ(full.shell_grid, kMesh);
      EXPECT_EQ(reduced.shell_grid, expected_grid);
      expect_same(reduced, full, precision == Precision::Single ? 1e-5 : 1e-12);
    }
  }
};

// kmax = 8.5 k_f: 3 kmax/k_f = 25.5, 26 = 2 x 13 is not FFT-friendly, 27 = 3^3 is.
TEST_F(ShellGrid, OddGridGivesTheFullMeshResults) { check(8.5, 27); }

// kmax = 6.5 k_f: 3 kmax/k_f = 19.5, 20 = 2^2 x 5.
TEST_F(ShellGrid, EvenGridGivesTheFullMeshResults) { check(6.5, 20); }

// The multipoles (docs/conventions.md: Redshift space): P_ell from the full mesh up to its own limit,
// B_ell on each leg from the shell grid's weighted fields, both as on the full mesh.
TEST_F(ShellGrid, MultipolesGiveTheFullMeshResults) {
  MeasureParams full_params = params(8.5, ShellGridChoice::Full, Precision::Double);
  full_params.multipoles = {0, 2, 4};
  MeasureParams reduced_params = full_params;
  reduced_params.shell_grid = ShellGridChoice::Auto;
  const Measurement full = run_measure(full_params, comm_), reduced = run_measure(reduced_params, comm_);
  EXPECT_EQ(reduced.shell_grid, 27);
  expect_same(reduced, full, 1e-12);
  ASSERT_EQ(reduced.power().multipoles.at("P2").size(), full.power().size());
  for (std::size_t b = 0; b < full.power().size(); ++b) {
    EXPECT_EQ(reduced.power().multipoles.at("P2")[b], full.power().multipoles.at("P2")[b]) << b;
    EXPECT_EQ(reduced.power().multipoles.at("P4")[b], full.power().multipoles.at("P4")[b]) << b;
  }
  const auto& r = reduced.bispectrum();
  const auto& f = full.bispectrum();
  ASSERT_EQ(r.multipoles.at("B2_1").size(), f.size());
  // Every weighted multipole, B2_1 ... B4_3, and its Gaussian variance.
  for (const int ell : {2, 4})
    for (int leg = 0; leg < 3; ++leg) {
      const std::vector<double>& column_f = bispectrum_multipole(f, ell, leg);
      const std::vector<double>& variance_f = bispectrum_multipole(f, ell, leg, MultipolePart::var_gauss);
      const std::vector<double>& column_r = bispectrum_multipole(r, ell, leg);
      const std::vector<double>& variance_r = bispectrum_multipole(r, ell, leg, MultipolePart::var_gauss);
      double largest = 0, largest_variance = 0;
      for (std::size_t t = 0; t < f.size(); ++t) {
        largest = std::max(largest, std::abs(column_f[t]));
        largest_variance = std::max(largest_variance, variance_f[t]);
      }
      ASSERT_GT(largest, 0);
      ASSERT_EQ(column_r.size(), f.size());
      for (std::size_t t = 0; t < f.size(); ++t) {
        EXPECT_NEAR(column_r[t], column_f[t], 1e-12 * largest)
            << "B" << ell << "_" << leg + 1 << " triangle " << t;
        EXPECT_NEAR(variance_r[t], variance_f[t], 1e-12 * largest_variance)
            << "B" << ell << "_" << leg + 1 << "_var_gauss triangle " << t;
      }
    }
}

// The geometry cache is keyed by the shell grid: a cache written by a run on the full mesh is not
// taken for the reduced grid's (nor the other way round), and each run reuses its own.
TEST_F(ShellGrid, GeometryCacheKeyedByTheShellGrid) {
  MeasureParams full = params(8.5, ShellGridChoice::Full, Precision::Double);
  MeasureParams reduced = params(8.5, ShellGridChoice::Auto, Precision::Double);
  full.cache_dir = reduced.cache_dir = path("cache");
  const Measurement full_first = run_measure(full, comm_);
  const Binning binning = make_binning(kMesh, kBox, 1, 0, reduced.kmax, false);
  const std::vector<Triangle> triangles = make_triangles(binning, true);
  const std::string full_file = geometry_cache_file(full.cache_dir, binning, triangles);
  const std::string reduced_file = geometry_cache_file(full.cache_dir, on_shell_grid(binning, 27), triangles);
  ASSERT_NE(full_file, reduced_file);
  if (root()) {
    EXPECT_EQ(access(full_file.c_str(), R_OK), 0) << full_file;
    EXPECT_NE(access(reduced_file.c_str(), R_OK), 0) << reduced_file;
  }
  const Measurement reduced_first = run_measure(reduced, comm_);
  if (root()) {
    EXPECT_EQ(access(reduced_file.c_str(), R_OK), 0) << reduced_file;
  }
  const Measurement reduced_again = run_measure(reduced, comm_);
  const Measurement full_again = run_measure(full, comm_);
  expect_same(reduced_first, full_first, 1e-12);
  expect_same(reduced_again, full_again, 1e-12);
}

}  // namespace
}  // namespace bispec
