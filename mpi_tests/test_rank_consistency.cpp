// The same snapshot measured on 1, 2, … ranks (sub-communicators of the test's world) gives the same
// P and B to round-off: slabs, particle exchange, ghost planes and reductions do not change answers.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "bispec/example/demo_snapshot.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

void expect_same(const Measurement& a, const Measurement& b, double tolerance, const std::string& what) {
  ASSERT_EQ(a.power().size(), b.power().size());
  ASSERT_EQ(a.bispectrum().size(), b.bispectrum().size());
  for (std::size_t i = 0; i < a.power().size(); ++i)
    EXPECT_NEAR(a.power().P[i] / b.power().P[i], 1.0, tolerance) << what << " P bin " << i;
  for (std::size_t t = 0; t < a.bispectrum().size(); ++t) {
    EXPECT_EQ(a.bispectrum().ntri[t], b.bispectrum().ntri[t]) << what << " triangle " << t;
    EXPECT_NEAR(a.bispectrum().B[t] / b.bispectrum().B[t], 1.0, tolerance) << what << " B triangle " << t;
    EXPECT_NEAR(a.bispectrum().k1_eff[t], b.bispectrum().k1_eff[t], 1e-12) << what;
    EXPECT_NEAR(a.bispectrum().cos12_eff[t], b.bispectrum().cos12_eff[t], 1e-12) << what;
  }
}

// Measures `params` on the first s ranks of the world for s = 1..size; compares on world rank 0.
void check_every_rank_count(MeasureParams params, const std::string& what) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<Measurement> results;
  for (int s = 1; s <= size; ++s) {
    MPI_Comm sub = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, rank < s ? 0 : MPI_UNDEFINED, rank, &sub);
    if (sub != MPI_COMM_NULL) {
      params.output.clear();
      results.push_back(run_measure(params, sub));
      EXPECT_EQ(results.back().n_ranks, s);
      MPI_Comm_free(&sub);
    }
  }
  if (rank == 0) {
    ASSERT_EQ(static_cast<int>(results.size()), size);
    EXPECT_GE(results[0].bispectrum().size(), 1u);
    for (int s = 1; s < size; ++s) expect_same(results[0], results[s], 1e-6, what + " at " + std::to_string(s + 1) + " ranks");
  }
}

class RankConsistency : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::shared_temp_dir("bispec_consistency", MPI_COMM_WORLD);
    DemoSnapshotSpec spec;
    spec.particles_per_side = 40;
    spec.box = 400.0;
    write_demo_snapshot(dir_ + "/demo", spec, MPI_COMM_WORLD);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  static void TearDownTestSuite() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank == 0) std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  static MeasureParams params(int ngrid, MassAssignment mas, bool interlace) {
    MeasureParams p;
    p.input = dir_ + "/demo.hdf5";
    p.ngrid = ngrid;
    p.mas = mas;
    p.interlace = interlace;
    p.quiet = true;
    p.cache_dir = "none";  // every rank count must compute the triangle geometry itself
    p.shot_noise = ShotNoiseMode::Poisson;
    return p;
  }
  static std::string dir_;
};
std::string RankConsistency::dir_;

TEST_F(RankConsistency, CicSameAtEveryRankCount) { check_every_rank_count(params(32, MassAssignment::CIC, false), "CIC"); }

// 40^3 on 3 ranks gives slabs of 14, 14, 12 planes; PCS with interlacing has the widest stencil.
TEST_F(RankConsistency, PcsInterlacedSameAtEveryRankCount) {
  check_every_rank_count(params(40, MassAssignment::PCS, true), "PCS interlaced");
}

// 6^3 mesh on 3 ranks: slabs of two planes, thinner than the PCS stencil.
TEST_F(RankConsistency, ThinSlabsSameAtEveryRankCount) {
  MeasureParams p = params(6, MassAssignment::PCS, false);
  p.dk = 1;
  check_every_rank_count(p, "PCS 6^3");
}

}  // namespace
}  // namespace bispec
