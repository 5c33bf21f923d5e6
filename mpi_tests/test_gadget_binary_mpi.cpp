// Gadget binary snapshots at any rank count: the ranks' shares put together are the written
// particles, the same particles stored as HDF5 and as Gadget-1/2 binary in either byte order, kpc/h
// or Mpc/h and any number of pieces measure to the same P and B, and a damaged file fails every
// rank with an Error naming it and leaves no output.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/example/demo_snapshot.hpp"
#include "bispec/input/gadget_binary_reader.hpp"
#include "bispec/output/gadget_binary_writer.hpp"
#include "bispec/input/gadget_hdf5_reader.hpp"
#include "bispec/output/gadget_hdf5_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;
using testing::gather_on_root;
using testing::rank_of;
using testing::size_of;

GadgetBinaryWriteSpec binary_spec(double box, int nfiles, int snap_format, bool big_endian, bool kpc) {
  GadgetBinaryWriteSpec spec;
  spec.box = box;
  spec.redshift = 1.0;
  spec.nfiles = nfiles;
  spec.snap_format = snap_format;
  spec.big_endian = big_endian;
  spec.kpc = kpc;
  spec.double_precision = true;
  return spec;
}

class GadgetBinaryMpiTest : public testing::SharedTempDirTest {
 protected:
  GadgetBinaryMpiTest() : SharedTempDirTest("bispec_gbin_mpi") {}
};

TEST_F(GadgetBinaryMpiTest, SharesAreBalancedAndTogetherTheWrittenParticles) {
  const double box = 30.0;
  // Types 0 (per-particle masses), 1 and 4 (table masses): selecting {4, 0} interleaves pieces.
  std::vector<GadgetBinarySpecies> species(3);
  const std::size_t counts[3] = {17, 29, 8};
  const int types[3] = {0, 1, 4};
  for (std::size_t s = 0; s < 3; ++s) {
    species[s].ptype = types[s];
    species[s].table_mass = s == 0 ? 0 : 1.5 * static_cast<double>(s);
    for (std::size_t i = 0; i < 3 * counts[s]; ++i)
      species[s].pos.push_back(
          std::fmod(0.37 * static_cast<double>(i * (s + 2)) + 1.1 * static_cast<double>(s), box));
    if (s == 0)
      for (std::size_t i = 0; i < counts[s]; ++i)
        species[s].mass.push_back(1.0 + 0.125 * static_cast<double>(i % 5));
  }
  for (const int snap_format : {1, 2})
    for (const int nfiles : {1, 3}) {
      const std::string stem = path("share" + std::to_string(snap_format) + "_" + std::to_string(nfiles));
      if (root())
        write_gadget_binary(stem, binary_spec(box, nfiles, snap_format, snap_format == 2, false), species);
      MPI_Barrier(comm_);
      ParticleReadOptions options;
      options.ptypes = {4, 0};
      const ParticleInput input = read_gadget_binary(stem, options, comm_);
      const std::uint64_t n = counts[2] + counts[0];
      EXPECT_EQ(input.info.n_total, n);
      const auto local_n = static_cast<std::uint64_t>(input.particles.size());
      const auto size = static_cast<std::uint64_t>(size_of(comm_));
      EXPECT_GE(local_n, n / size);
      EXPECT_LE(local_n, n / size + 1);
      ASSERT_EQ(input.particles.mass.size(), input.particles.size());

      const auto all_pos = gather_on_root(input.particles.pos, comm_);
      const auto all_mass = gather_on_root(input.particles.mass, comm_);
      if (root()) {
        std::vector<double> pos = species[2].pos, mass(counts[2], species[2].table_mass);
        pos.insert(pos.end(), species[0].pos.begin(), species[0].pos.end());
        mass.insert(mass.end(), species[0].mass.begin(), species[0].mass.end());
        EXPECT_EQ(all_pos, pos) << stem;
        EXPECT_EQ(all_mass, mass) << stem;
      }
      MPI_Barrier(comm_);
    }
}

void expect_same_measurement(const Measurement& a, const Measurement& b, const std::string& what) {
  ASSERT_EQ(a.power().size(), b.power().size()) << what;
  ASSERT_EQ(a.bispectrum().size(), b.bispectrum().size()) << what;
  ASSERT_GE(a.bispectrum().size(), 1u);
  const auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-6 * std::max(std::abs(x), std::abs(y));
  };
  for (std::size_t i = 0; i < a.power().size(); ++i)
    EXPECT_TRUE(close(a.power().P[i], b.power().P[i]))
        << what << " P bin " << i << ": " << a.power().P[i] << " vs " << b.power().P[i];
  for (std::size_t t = 0; t < a.bispectrum().size(); ++t)
    EXPECT_TRUE(close(a.bispectrum().B[t], b.bispectrum().B[t]))
        << what << " B triangle " << t << ": " << a.bispectrum().B[t] << " vs " << b.bispectrum().B[t];
  EXPECT_EQ(a.n_particles, b.n_particles) << what;
  EXPECT_DOUBLE_EQ(a.box_size, b.box_size) << what;
  EXPECT_DOUBLE_EQ(a.redshift, b.redshift) << what;
}

TEST_F(GadgetBinaryMpiTest, HdfAndEveryBinaryLayoutMeasureTheSame) {
  // Clustered particles (the demo's Zel'dovich lattice), so P and B are far from zero.
  DemoSnapshotSpec demo;
  demo.particles_per_side = 24;
  demo.box = 300.0;
  write_demo_snapshot(path("demo"), demo, comm_);
  MPI_Barrier(comm_);
  if (root()) {
    const ParticleInput all = read_gadget_hdf5(path("demo.hdf5"), {}, MPI_COMM_SELF);
    GadgetHdf5WriteSpec h5;
    h5.box = all.info.box;
    h5.redshift = 1.0;
    h5.double_precision = true;
    write_gadget_hdf5(path("as_hdf5"), h5, all.particles.pos);
    const std::vector<GadgetBinarySpecies> dm = {{1, all.particles.pos, {}, 1.0, {}}};
    write_gadget_binary(path("g1_le"), binary_spec(all.info.box, 1, 1, false, false), dm);
    write_gadget_binary(path("g1_be"), binary_spec(all.info.box, 1, 1, true, false), dm);
    write_gadget_binary(path("g2_kpc"), binary_spec(all.info.box, 4, 2, false, true), dm);
    write_gadget_binary(path("g2_be"), binary_spec(all.info.box, 3, 2, true, false), dm);
  }
  MPI_Barrier(comm_);

  const auto measure = [&](const std::string& input, InputFormat format) {
    MeasureParams p;
    p.input = input;
    p.format = format;
    p.ngrid = 24;
    p.dk = 1;
    p.mas = MassAssignment::TSC;
    p.quiet = true;
    p.shot_noise = ShotNoiseMode::Poisson;
    return run_measure(p, comm_);
  };
  const Measurement reference = measure(path("as_hdf5.hdf5"), InputFormat::Auto);
  EXPECT_GT(reference.bispectrum().size(), 10u);
  for (const char* name : {"g1_le", "g1_be", "g2_kpc", "g2_be"}) {
    expect_same_measurement(measure(path(name), InputFormat::Auto), reference, name);
    expect_same_measurement(measure(path(name), InputFormat::Gadget), reference,
                            std::string(name) + " --format gadget");
  }
}

// Runs `bispec measure` on `input` on every rank; each must throw an Error naming `where` and
// mentioning `needle`, and no output may appear.
void expect_every_rank_refuses(const std::string& input, InputFormat format, const std::string& where,
                               const std::string& needle, const std::string& output, MPI_Comm comm) {
  MeasureParams p;
  p.input = input;
  p.format = format;
  // 16: one bispectrum bin fits below N k_f / 3, so that the run gets as far as reading the
  // particles (streamed with the assignment, after the binning is checked).
  p.ngrid = 16;
  p.quiet = true;
  p.output = output;
  int threw = 0;
  try {
    run_measure(p, comm);
  } catch (const Error& e) {
    threw = 1;
    EXPECT_EQ(e.where(), where) << e.message();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.message() << " lacks " << needle;
  }
  int everyone = 0;
  MPI_Allreduce(&threw, &everyone, 1, MPI_INT, MPI_MIN, comm);
  EXPECT_EQ(everyone, 1) << input << ": some rank did not throw";
  MPI_Barrier(comm);
  EXPECT_FALSE(fs::exists(output)) << output;
}

std::vector<unsigned char> file_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_file_bytes(const std::string& p, const std::vector<unsigned char>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

TEST_F(GadgetBinaryMpiTest, DamagedFilesFailEveryRankAndWriteNothing) {
  const double box = 20.0;
  std::vector<double> pos;
  for (std::size_t i = 0; i < 3 * 40; ++i) pos.push_back(std::fmod(0.77 * static_cast<double>(i), box));
  const std::vector<GadgetBinarySpecies> dm = {{1, pos, {}, 1.0, {}}};
  auto nan_pos = pos;
  nan_pos.back() = std::numeric_limits<double>::quiet_NaN();  // in the last piece, read by the last rank
  if (root()) {
    // Little-endian float format 1: POS payload at 268, 480 bytes, closing marker at 748.
    GadgetBinaryWriteSpec float_le = binary_spec(box, 1, 1, false, false);
    float_le.double_precision = false;
    write_gadget_binary(path("truncated"), float_le, dm);
    auto bytes = file_bytes(path("truncated"));
    bytes.resize(600);
    put_file_bytes(path("truncated"), bytes);

    write_gadget_binary(path("marker"), float_le, dm);
    bytes = file_bytes(path("marker"));
    bytes[748] ^= 0x01;
    put_file_bytes(path("marker"), bytes);

    write_gadget_binary(path("missing"), binary_spec(box, 3, 2, true, false), dm);
    fs::remove(path("missing.2"));

    write_gadget_binary(path("nan"), binary_spec(box, 2, 2, true, true), {{1, nan_pos, {}, 1.0, {}}});
    put_file_bytes(path("empty"), {});
  }
  MPI_Barrier(comm_);
  const std::string out = path("bk.h5");
  expect_every_rank_refuses(path("truncated"), InputFormat::Auto, path("truncated"), "truncated", out, comm_);
  expect_every_rank_refuses(path("marker"), InputFormat::Auto, path("marker"), "closes with", out, comm_);
  expect_every_rank_refuses(path("missing"), InputFormat::Auto, path("missing.2"), "missing piece 2 of 3",
                            out, comm_);
  expect_every_rank_refuses(path("nan"), InputFormat::Gadget, path("nan.1"), "non-finite coordinate", out,
                            comm_);
  expect_every_rank_refuses(path("empty"), InputFormat::Gadget, path("empty"), "empty file", out, comm_);
  expect_every_rank_refuses(path("empty"), InputFormat::Auto, path("empty"), "not a recognised", out, comm_);
}

}  // namespace
}  // namespace bispec
