// Snapshots read, distributed and assigned in chunks: the mesh of many chunks equals that of one
// chunk and that of the whole snapshot read at once (the in-memory path, positions in double),
// for multi-file Gadget HDF5 and Gadget binary snapshots, every scheme, with and without
// interlacing; `bispec measure` gives the same P and B with a forced small chunk as with one chunk
// and as the particles measured from memory; every rank takes part in the same number of rounds,
// and a bad value in a later chunk fails on every rank with no output written. In redshift space
// (--rsd-axis y and all) each chunk is moved as it is read: P, P2 and B of many chunks equal those of
// the whole snapshot read into memory and moved at once, for both snapshot formats.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/core/log.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/input/gadget_binary_reader.hpp"
#include "bispec/output/gadget_binary_writer.hpp"
#include "bispec/input/gadget_hdf5_reader.hpp"
#include "bispec/output/gadget_hdf5_writer.hpp"
#include "bispec/input/particle_stream.hpp"
#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

using testing::rank_of;
using testing::size_of;

constexpr double box = 100.0;
constexpr std::size_t n_particles = 2000;

// Clustered positions (so that P and B are far from noise-free zero): a few clumps plus a
// uniform part, from a fixed linear congruential sequence.
std::vector<double> clustered_positions(std::size_t n, double side) {
  std::uint64_t state = 12345;
  const auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53);
  };
  std::vector<double> pos(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool clump = i % 3 != 0;
    const double cx = 0.2 + 0.15 * static_cast<double>(i % 4), spread = 0.05;
    for (int d = 0; d < 3; ++d) {
      const double u = uniform();
      const double x = clump ? cx + 0.1 * d + spread * (u - 0.5) : u;
      pos[3 * i + static_cast<std::size_t>(d)] = side * (x - std::floor(x));
    }
  }
  return pos;
}

// The largest |a - b| over this rank's modes, against the largest |a|, over all ranks.
double relative_mode_difference(const SlabField<double>& a, const SlabField<double>& b, MPI_Comm comm) {
  const SlabLayout& l = a.layout();
  double worst[2] = {0, 0};
  for (std::ptrdiff_t x = 0; x < l.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < l.n; ++y)
      for (std::ptrdiff_t z = 0; z < l.nz_complex(); ++z) {
        const std::size_t i = l.complex_index(x, y, z);
        worst[0] = std::max(worst[0], std::abs(a.modes()[i] - b.modes()[i]));
        worst[1] = std::max(worst[1], std::abs(a.modes()[i]));
      }
  double global[2] = {0, 0};
  MPI_Allreduce(worst, global, 2, MPI_DOUBLE, MPI_MAX, comm);
  return global[1] > 0 ? global[0] / global[1] : 1.0;
}

class StreamedParticles : public testing::SharedTempDirTest {
 protected:
  StreamedParticles() : SharedTempDirTest("bispec_stream") {}

  // Three HDF5 pieces (float coordinates, Mpc/h) and two Gadget binary pieces (float, kpc/h).
  void write_snapshots() {
    if (root()) {
      GadgetHdf5WriteSpec spec;
      spec.box = box;
      spec.nfiles = 3;
      write_gadget_hdf5(path("snap"), spec, clustered_positions(n_particles, box));
      GadgetBinaryWriteSpec binary;
      binary.box = box;
      binary.nfiles = 2;
      binary.kpc = true;
      GadgetBinarySpecies species;
      species.pos = clustered_positions(n_particles, box);
      write_gadget_binary(path("gadget"), binary, {species});
    }
    MPI_Barrier(comm_);
  }

  // `params` in chunks of `chunk` particles, with the root rank's log in `log_text`.
  Measurement measure_logged(MeasureParams params, long long chunk, std::string& log_text) {
    params.chunk_particles = chunk;
    if (root()) ::testing::internal::CaptureStdout();
    const Measurement m = run_measure(params, comm_);
    if (root()) log_text = ::testing::internal::GetCapturedStdout();
    return m;
  }

  // The largest share of any rank, in chunks of `chunk` (the rounds every rank must take).
  std::uint64_t expected_rounds(std::uint64_t chunk) const {
    const auto size = static_cast<std::uint64_t>(size_of(comm_));
    const std::uint64_t largest = (n_particles + size - 1) / size;
    return (largest + chunk - 1) / chunk;
  }
};

MeasureParams mesh_params(MassAssignment mas, bool interlace) {
  MeasureParams params;
  params.ngrid = 16;
  params.mas = mas;
  params.interlace = interlace;
  params.quiet = true;
  return params;
}

TEST_F(StreamedParticles, MeshOfManyChunksEqualsOneChunkAndTheWholeReadForEveryScheme) {
  write_snapshots();
  const Log log(comm_, true);
  const SlabLayout layout = make_slab_layout(16, comm_);
  for (const bool binary : {false, true}) {
    const std::string input = binary ? path("gadget") : path("snap");
    const std::vector<MassAssignment> schemes =
        binary ? std::vector<MassAssignment>{MassAssignment::CIC, MassAssignment::PCS}
               : std::vector<MassAssignment>{MassAssignment::NGP, MassAssignment::CIC, MassAssignment::TSC,
                                             MassAssignment::PCS};
    for (const MassAssignment mas : schemes) {
      for (const bool interlace : {false, true}) {
        const MeasureParams params = mesh_params(mas, interlace);
        const std::string what = input + " " + to_string(mas) + (interlace ? " interlaced" : "");
        ParticleInput whole =
            binary ? read_gadget_binary(input, {}, comm_) : read_gadget_hdf5(input, {}, comm_);
        const SlabField<double> reference =
            density_modes_from_particles(std::move(whole.particles), layout, box, params, log, comm_);

        auto one =
            binary ? open_gadget_binary_stream(input, {}, comm_) : open_gadget_hdf5_stream(input, {}, comm_);
        EXPECT_TRUE(one->float_positions()) << what;
        StreamedRead one_read;
        const SlabField<double> single =
            density_modes_from_stream(*one, n_particles, layout, box, params, log, comm_, one_read);
        EXPECT_EQ(one_read.chunks, 1u) << what;
        EXPECT_EQ(one_read.info.n_total, n_particles) << what;

        const std::uint64_t chunk = 97;
        auto many =
            binary ? open_gadget_binary_stream(input, {}, comm_) : open_gadget_hdf5_stream(input, {}, comm_);
        StreamedRead many_read;
        const SlabField<double> chunked =
            density_modes_from_stream(*many, chunk, layout, box, params, log, comm_, many_read);
        EXPECT_EQ(many_read.chunks, expected_rounds(chunk)) << what;
        EXPECT_GE(many_read.chunks, 7u) << what;
        EXPECT_EQ(many_read.info.n_total, n_particles) << what;

        // Chunks change only the order of the deposit's sums: double rounding. The whole read
        // holds the positions in double; in Mpc/h they are the file's floats exactly, in kpc/h
        // they are rounded to float after the conversion (float rounding).
        EXPECT_LT(relative_mode_difference(chunked, single, comm_), 1e-12) << what;
        EXPECT_LT(relative_mode_difference(chunked, reference, comm_), binary ? 1e-5 : 1e-12) << what;
      }
    }
  }
}

// A rank whose share is done still takes part in every round: with more chunks on some ranks than
// others (shares differ by one particle, one chunk per particle) the exchange still completes.
TEST_F(StreamedParticles, RanksWithFewerChunksTakePartInEveryRound) {
  if (root()) {
    GadgetHdf5WriteSpec spec;
    spec.box = box;
    spec.nfiles = 2;
    write_gadget_hdf5(path("odd"), spec, clustered_positions(7, box));
  }
  MPI_Barrier(comm_);
  const Log log(comm_, true);
  const SlabLayout layout = make_slab_layout(8, comm_);
  MeasureParams params = mesh_params(MassAssignment::CIC, true);
  params.ngrid = 8;
  auto stream = open_gadget_hdf5_stream(path("odd"), {}, comm_);
  StreamedRead read;
  const SlabField<double> field =
      density_modes_from_stream(*stream, 1, layout, box, params, log, comm_, read);
  const auto size = static_cast<std::uint64_t>(size_of(comm_));
  EXPECT_EQ(read.chunks, (7 + size - 1) / size);
  EXPECT_EQ(read.info.n_total, 7u);
}

// run_measure on the three-piece snapshot: a forced chunk of 50 particles per rank against one
// chunk, and against the same particles measured from memory (read whole, positions in double).
TEST_F(StreamedParticles, MeasuredPowerAndBispectrumDoNotDependOnTheChunks) {
  write_snapshots();
  MeasureParams params;
  params.input = path("snap.0.hdf5");
  params.ngrid = 16;
  params.dk = 1;  // bins of k_f: a few triangles below N k_f / 3
  params.mas = MassAssignment::TSC;
  params.interlace = true;
  params.cache_dir = "none";
  params.quiet = false;
  std::string one_log, many_log;
  const Measurement one = measure_logged(params, 0, one_log);
  const Measurement many = measure_logged(params, 50, many_log);
  MeasureParams memory = params;
  memory.quiet = true;
  const Measurement whole = measure_particles(read_gadget_hdf5(params.input, {}, comm_), memory, comm_);
  if (!root()) return;
  EXPECT_NE(one_log.find("in 1 chunk(s) of up to"), std::string::npos) << one_log;
  const std::string rounds = "in " + std::to_string(expected_rounds(50)) + " chunk(s) of up to 50 per rank";
  EXPECT_NE(many_log.find(rounds), std::string::npos) << many_log;
  ASSERT_EQ(one.power().size(), many.power().size());
  ASSERT_EQ(one.bispectrum().size(), many.bispectrum().size());
  ASSERT_GE(one.bispectrum().size(), 3u);
  for (const Measurement* other : {&many, &whole}) {
    for (std::size_t i = 0; i < one.power().size(); ++i)
      EXPECT_NEAR(other->power().P[i] / one.power().P[i], 1.0, 1e-9) << "P bin " << i;
    for (std::size_t t = 0; t < one.bispectrum().size(); ++t) {
      EXPECT_EQ(other->bispectrum().ntri[t], one.bispectrum().ntri[t]);
      EXPECT_NEAR(other->bispectrum().B[t], one.bispectrum().B[t], 1e-6 * std::abs(one.bispectrum().B[t]) + 1e-9)
          << "B triangle " << t;
    }
    EXPECT_EQ(other->shot_noise, one.shot_noise);
    EXPECT_EQ(other->n_particles, n_particles);
  }
}

// A non-finite coordinate in the last piece, reached in a later chunk on whichever rank reads it:
// every rank throws the same Error naming that piece, and measure writes nothing.
TEST_F(StreamedParticles, BadValueInALaterChunkFailsOnEveryRankWithNoOutput) {
  if (root()) {
    GadgetHdf5WriteSpec spec;
    spec.box = box;
    spec.nfiles = 3;
    std::vector<double> pos = clustered_positions(n_particles, box);
    pos[3 * (n_particles - 5) + 1] = std::numeric_limits<double>::quiet_NaN();
    write_gadget_hdf5(path("bad"), spec, pos);
  }
  MPI_Barrier(comm_);
  const Log log(comm_, true);
  const SlabLayout layout = make_slab_layout(16, comm_);
  auto stream = open_gadget_hdf5_stream(path("bad"), {}, comm_);
  StreamedRead read;
  try {
    density_modes_from_stream(*stream, 40, layout, box, mesh_params(MassAssignment::CIC, true), log, comm_,
                              read);
    ADD_FAILURE() << "no error on rank " << rank_of(comm_);
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("bad.2.hdf5"), std::string::npos) << e.message();
    EXPECT_NE(std::string(e.what()).find("non-finite coordinate"), std::string::npos) << e.message();
  }
  MeasureParams params;
  params.input = path("bad");
  params.ngrid = 16;
  params.chunk_particles = 40;
  params.cache_dir = "none";
  params.quiet = true;
  params.output = path("out.h5");
  EXPECT_THROW(run_measure(params, comm_), Error);
  MPI_Barrier(comm_);
  EXPECT_FALSE(std::filesystem::exists(path("out.h5")));
}

// Velocities for clustered_positions: a few streams of u (km/s) plus a spread, so that moving along
// any axis changes the field.
std::vector<double> stream_velocities(std::size_t n) {
  std::vector<double> vel(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = 0; d < 3; ++d)
      vel[3 * i + d] =
          400.0 * static_cast<double>(i % 4) - 600 + 37.0 * static_cast<double>((7 * i + 3 * d) % 11);
  return vel;
}

// --rsd-axis y and all on snapshots with velocities (three float HDF5 pieces, two float Gadget
// binary pieces in kpc/h): streamed in chunks of 50 particles per rank, and in one chunk, against
// the particles read whole (positions in double) and moved in memory. Float positions moved in
// double and kept in float: agreement to float rounding.
TEST_F(StreamedParticles, RedshiftSpaceChunksEqualTheWholeRead) {
  const std::vector<double> pos = clustered_positions(n_particles, box);
  const std::vector<double> vel = stream_velocities(n_particles);
  if (root()) {
    GadgetBinaryWriteSpec binary;
    binary.box = box;
    binary.redshift = 0.5;
    binary.nfiles = 2;
    binary.kpc = true;
    GadgetBinarySpecies species;
    species.pos = pos;
    species.vel = vel;
    write_gadget_binary(path("rsd_gadget"), binary, {species});
  }
  GadgetHdf5WriteSpec spec;
  spec.box = box;
  spec.redshift = 0.5;
  spec.nfiles = 3;
  const bool r = root();
  write_gadget_hdf5_parallel(path("rsd_snap"), spec, r ? pos : std::vector<double>{},
                             r ? std::vector<float>(vel.begin(), vel.end()) : std::vector<float>{},
                             r ? 0 : n_particles, comm_);
  MPI_Barrier(comm_);
  for (const std::string input : {"rsd_snap.0.hdf5", "rsd_gadget.0"}) {
    for (const bool all_axes : {false, true}) {
      const std::string what = input + (all_axes ? " --rsd-axis all" : " --rsd-axis y");
      MeasureParams params;
      params.input = path(input);
      params.ngrid = 16;
      params.cache_dir = "none";
      params.multipoles = {0, 2};
      if (all_axes)
        params.rsd_all_axes = true;
      else
        params.rsd_axis = 1;
      std::string one_log, many_log;
      const Measurement one = measure_logged(params, 0, one_log);
      const Measurement many = measure_logged(params, 50, many_log);
      ParticleReadOptions options;
      options.velocities = true;
      MeasureParams memory = params;
      memory.quiet = true;
      const bool binary = input == "rsd_gadget.0";
      const Measurement whole = measure_particles(binary ? read_gadget_binary(params.input, options, comm_)
                                                         : read_gadget_hdf5(params.input, options, comm_),
                                                  memory, comm_);
      MeasureParams real = params;
      real.rsd_axis.reset();
      real.rsd_all_axes = false;
      real.quiet = true;
      const Measurement real_space = run_measure(real, comm_);
      if (!root()) continue;
      const std::string rounds =
          "in " + std::to_string(expected_rounds(50)) + " chunk(s) of up to 50 per rank";
      EXPECT_NE(many_log.find(rounds), std::string::npos) << what << many_log;
      EXPECT_NE(
          many_log.find("each chunk moved into redshift space along " + std::string(all_axes ? "z" : "y")),
          std::string::npos)
          << what << many_log;
      EXPECT_NE(one_log.find("in 1 chunk(s) of up to"), std::string::npos) << what << one_log;
      ASSERT_GE(one.bispectrum().size(), 1u) << what;
      double change = 0;
      for (const Measurement* other : {&many, &whole}) {
        ASSERT_EQ(other->power().size(), one.power().size()) << what;
        for (std::size_t i = 0; i < one.power().size(); ++i) {
          EXPECT_NEAR(other->power().P[i] / one.power().P[i], 1.0, 1e-5) << what << " P bin " << i;
          EXPECT_NEAR(other->power().multipoles.at("P2")[i], one.power().multipoles.at("P2")[i], 1e-5 * std::abs(one.power().multipoles.at("P0")[i]))
              << what << " P2 bin " << i;
          change = std::max(change, std::abs(one.power().P[i] / real_space.power().P[i] - 1));
        }
        ASSERT_EQ(other->bispectrum().size(), one.bispectrum().size()) << what;
        for (std::size_t t = 0; t < one.bispectrum().size(); ++t)
          EXPECT_NEAR(other->bispectrum().B[t], one.bispectrum().B[t],
                      1e-5 * std::abs(one.bispectrum().B[t]) + 1e-9)
              << what << " B triangle " << t;
      }
      EXPECT_GT(change, 0.02) << what;  // the velocities moved the particles
    }
  }
}

}  // namespace
}  // namespace bispec
