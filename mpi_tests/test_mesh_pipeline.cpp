// A mesh file through the whole `measure` pipeline (reader, FFT, shells, triangle sums, output
// rows) against the brute-force mode sum, on 1, 2, … ranks (sub-communicators of the world).
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "bispec/io/measurement_writer.hpp"
#include "bispec/io/mesh_hdf5.hpp"
#include "bispec/pipeline/measure.hpp"
#include "direct_sum.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

constexpr int kN = 32;
constexpr double kBox = 250.0;

TEST(MeshPipeline, MatchesDirectSumAtEveryRankCount) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string dir = testing::shared_temp_dir("bispec_mesh", MPI_COMM_WORLD);
  const std::string mesh_path = dir + "/delta.h5";
  const std::vector<double> values = testing::quadratic_field(11, kN, 0.5);
  if (rank == 0) write_mesh_hdf5(mesh_path, "delta", kN, kBox, values, false, 1.0);
  MPI_Barrier(MPI_COMM_WORLD);

  const testing::DirectSum direct(values, kN);
  const double volume = kBox * kBox * kBox;
  for (int s = 1; s <= size; ++s) {
    MPI_Comm sub = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, rank < s ? 0 : MPI_UNDEFINED, rank, &sub);
    if (sub == MPI_COMM_NULL) continue;
    MeasureParams p;
    p.input = mesh_path;
    p.quiet = true;
    p.cache_dir = "none";  // compare freshly computed counts with the direct sum
    p.output = dir + "/out_" + std::to_string(s) + ".h5";
    run_measure(p, sub);
    MPI_Comm_free(&sub);
    if (rank != 0) continue;
    // Check what the user gets: the rows as written to the file.
    const Measurement m = read_measurement_hdf5(p.output);
    SCOPED_TRACE(std::to_string(s) + " ranks");
    EXPECT_EQ(m.ngrid, kN);
    EXPECT_DOUBLE_EQ(m.box_size, kBox);
    EXPECT_DOUBLE_EQ(m.redshift, 1.0);
    EXPECT_EQ(m.n_ranks, s);
    EXPECT_EQ(m.shot_noise_mode, "none");
    ASSERT_EQ(m.power.size(), 5u);
    for (std::size_t b = 0; b < m.power.size(); ++b) {
      const auto shell = direct.shell(1.5 + 3 * b, 4.5 + 3 * b);
      EXPECT_NEAR(m.power.P[b] / direct.power(shell, volume), 1.0, 1e-6);
    }
    ASSERT_EQ(m.bispectrum.size(), 9u);  // closed triangles of 3 shells
    for (std::size_t t = 0; t < m.bispectrum.size(); ++t) {
      const int i = m.bispectrum.i1[t], j = m.bispectrum.i2[t], l = m.bispectrum.i3[t];
      const auto ref = direct.triangle(direct.shell(1.5 + 3 * i, 4.5 + 3 * i), direct.shell(1.5 + 3 * j, 4.5 + 3 * j),
                                       1.5 + 3 * l, 4.5 + 3 * l);
      EXPECT_EQ(m.bispectrum.ntri[t], ref.count);
      const double b_ref = volume * volume * ref.sum_re / static_cast<double>(ref.count);
      EXPECT_NEAR(m.bispectrum.B[t] / b_ref, 1.0, 1e-5) << i << j << l;
      const double p1 = m.bispectrum.P1[t], p2 = m.bispectrum.P2[t], p3 = m.bispectrum.P3[t];
      EXPECT_NEAR(m.bispectrum.Q[t], m.bispectrum.B[t] / (p1 * p2 + p1 * p3 + p2 * p3), 1e-12 * std::abs(m.bispectrum.Q[t]));
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace bispec
