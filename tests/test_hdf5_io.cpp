// HDF5 readers and writers on tiny files: snapshots (one and several pieces, units, masses, wrap,
// every kind of bad file), format detection, meshes and measurement files.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/input/gadget_hdf5_reader.hpp"
#include "bispec/output/gadget_hdf5_writer.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/input/input_format.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "error_of.hpp"
#include "temp_dir_test.hpp"
#include "triangle_rows_check.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;

class Hdf5IoTest : public testing::TempDirTest {
 protected:
  Hdf5IoTest() : TempDirTest("bispec_io") {}
  std::vector<std::string> directory_listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::vector<double> random_positions(std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, box);
  std::vector<double> pos(3 * n);
  for (double& x : pos) x = uniform(rng);
  return pos;
}

double as_float(double x) { return static_cast<double>(static_cast<float>(x)); }

ParticleInput read(const std::string& path, const ParticleReadOptions& options = {}) {
  return read_gadget_hdf5(path, options, MPI_COMM_SELF);
}

using testing::error_of;

// Raw edits of a written file, to make the bad files the readers must refuse.
h5::Id open_for_edit(const std::string& path) {
  return h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
}

template <class Value>
void set_attribute(const std::string& path, const std::string& object, const std::string& name,
                   const Value& value) {
  const h5::Id file = open_for_edit(path);
  ASSERT_TRUE(file);
  const h5::Id target(H5Oopen(file.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  ASSERT_TRUE(target);
  h5::write_attribute(target.get(), name, value, path);
}

void delete_link(const std::string& path, const std::string& name) {
  const h5::Id file = open_for_edit(path);
  ASSERT_GE(H5Ldelete(file.get(), name.c_str(), H5P_DEFAULT), 0);
}

void delete_attribute(const std::string& path, const std::string& object, const std::string& name) {
  const h5::Id file = open_for_edit(path);
  ASSERT_GE(H5Adelete_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT), 0);
}

template <class T>
void add_dataset(const std::string& path, const std::string& name, const std::vector<T>& values,
                 const std::vector<hsize_t>& dims, hid_t file_type) {
  const h5::Id file = open_for_edit(path);
  h5::write_dataset(file.get(), name, values.data(), dims, file_type, path);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

GadgetHdf5WriteSpec spec_for(double box, int nfiles = 1, bool double_precision = true) {
  GadgetHdf5WriteSpec spec;
  spec.box = box;
  spec.redshift = 1.5;
  spec.nfiles = nfiles;
  spec.double_precision = double_precision;
  return spec;
}

// --- snapshots -------------------------------------------------------------------------------

TEST_F(Hdf5IoTest, SinglePieceDoubleRoundTripKeepsPositionsAndHeader) {
  const auto pos = random_positions(50, 100.0, 1);
  auto spec = spec_for(100.0);
  spec.fnl = -100;
  spec.seed = 42;
  spec.lattice_ics = true;
  const auto files = write_gadget_hdf5(path("snap"), spec, pos);
  ASSERT_EQ(files, std::vector<std::string>{path("snap.hdf5")});

  const ParticleInput input = read(path("snap.hdf5"));
  EXPECT_EQ(input.particles.pos, pos);
  EXPECT_TRUE(input.particles.mass.empty());
  const SnapshotInfo& info = input.info;
  EXPECT_EQ(info.n_total, 50u);
  EXPECT_DOUBLE_EQ(info.box, 100.0);
  EXPECT_DOUBLE_EQ(info.redshift, 1.5);
  EXPECT_DOUBLE_EQ(info.length_to_mpc, 1.0);
  EXPECT_DOUBLE_EQ(info.weights.n_effective(), 50.0);
  EXPECT_EQ(info.n_wrapped, 0u);
  EXPECT_TRUE(info.lattice_ics);
  ASSERT_TRUE(info.fnl && info.seed);
  EXPECT_DOUBLE_EQ(*info.fnl, -100);
  EXPECT_EQ(*info.seed, 42);
  EXPECT_EQ(info.files, files);

  const h5::Id file = h5::open_file(files[0]);
  const h5::Id header = h5::open_group(file.get(), "Header", files[0]);
  EXPECT_DOUBLE_EQ(h5::read_attribute_double(header.get(), "Time", "Header", files[0]), 1 / 2.5);
  const auto ids = h5::read_dataset_1d<std::uint64_t>(file.get(), "PartType1/ParticleIDs", files[0]);
  ASSERT_EQ(ids.size(), 50u);
  EXPECT_EQ(ids.front(), 1u);
  EXPECT_EQ(ids.back(), 50u);
}

// Gadget-4 stops unless NumPart_ThisFile, NumPart_Total, NumPart_Total_HighWord and MassTable have
// exactly its build's NTYPES entries; the writer writes spec.ntypes of each (6 by default, Gadget-4's
// default), and the reader takes any count.
TEST_F(Hdf5IoTest, PerTypeArraysHaveTheRequestedLengthAndReadBack) {
  const auto pos = random_positions(20, 50.0, 3);
  for (const int ntypes : {2, 6}) {
    auto spec = spec_for(50.0, 2);
    if (ntypes != 6) spec.ntypes = ntypes;
    const std::string stem = path("types" + std::to_string(ntypes));
    const auto files = write_gadget_hdf5(stem, spec, pos);
    for (const std::string& file : files) {
      const h5::Id f = h5::open_file(file);
      const h5::Id header = h5::open_group(f.get(), "Header", file);
      for (const char* name : {"NumPart_ThisFile", "NumPart_Total", "NumPart_Total_HighWord"})
        EXPECT_EQ(h5::read_attribute_integers(header.get(), name, "Header", file).size(),
                  static_cast<std::size_t>(ntypes))
            << file << " " << name;
      const auto mass_table = h5::read_attribute_doubles(header.get(), "MassTable", "Header", file);
      ASSERT_EQ(mass_table.size(), static_cast<std::size_t>(ntypes)) << file;
      EXPECT_EQ(mass_table[1], spec.particle_mass);
      EXPECT_EQ(h5::read_attribute_integers(header.get(), "NumPart_Total", "Header", file)[1], 20);
    }
    const ParticleInput input = read(stem);
    EXPECT_EQ(input.particles.pos, pos);
    EXPECT_EQ(input.info.n_total, 20u);
  }
  auto only_gas = spec_for(50.0);
  only_gas.ntypes = 1;  // type 1 does not exist with NTYPES = 1
  EXPECT_EQ(error_of([&] { write_gadget_hdf5(path("bad"), only_gas, pos); }).where(), path("bad"));
}

TEST_F(Hdf5IoTest, FourFloatPiecesReadBackInOrder) {
  const auto pos = random_positions(103, 250.0, 2);
  const auto files = write_gadget_hdf5(path("snap_005"), spec_for(250.0, 4, false), pos);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(files[3], path("snap_005.3.hdf5"));

  const ParticleInput input = read(path("snap_005"));
  ASSERT_EQ(input.particles.pos.size(), pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) EXPECT_EQ(input.particles.pos[i], as_float(pos[i])) << i;
  EXPECT_EQ(input.info.n_total, 103u);
  EXPECT_EQ(input.info.files, files);
  EXPECT_FALSE(input.info.lattice_ics);
  EXPECT_FALSE(input.info.fnl.has_value());
}

TEST_F(Hdf5IoTest, KpcAndMpcFilesGiveTheSamePositions) {
  const auto pos = random_positions(40, 500.0, 3);
  for (const bool double_precision : {false, true}) {
    auto spec = spec_for(500.0, 2, double_precision);
    write_gadget_hdf5(path("mpc"), spec, pos);
    spec.kpc = true;
    write_gadget_hdf5(path("kpc"), spec, pos);
    const ParticleInput mpc = read(path("mpc"));
    const ParticleInput kpc = read(path("kpc"));
    EXPECT_DOUBLE_EQ(mpc.info.length_to_mpc, 1.0);
    EXPECT_DOUBLE_EQ(kpc.info.length_to_mpc, 1e-3);
    EXPECT_NEAR(kpc.info.box, 500.0, 1e-9);
    ASSERT_EQ(kpc.particles.pos.size(), pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
      EXPECT_NEAR(kpc.particles.pos[i], mpc.particles.pos[i], 1e-6 * pos[i]) << i;
      EXPECT_NEAR(kpc.particles.pos[i], pos[i], 1e-6 * pos[i]) << i;
    }
  }
}

TEST_F(Hdf5IoTest, LengthUnitFallsBackToBoxSizeAndExplicitUnitWins) {
  const auto pos = random_positions(10, 100.0, 4);
  auto spec = spec_for(100.0);
  spec.kpc = true;  // BoxSize 1e5 in the file
  write_gadget_hdf5(path("snap"), spec, pos);
  delete_link(path("snap.hdf5"), "Parameters");
  EXPECT_DOUBLE_EQ(read(path("snap")).info.length_to_mpc, 1e-3);  // BoxSize > 20000

  ParticleReadOptions as_mpc;
  as_mpc.length_unit = LengthUnit::Mpc;
  const ParticleInput forced = read(path("snap"), as_mpc);
  EXPECT_DOUBLE_EQ(forced.info.box, 1e5);
  EXPECT_NEAR(forced.particles.pos[0], 1e3 * pos[0], 1e-9 * 1e3 * pos[0]);

  EXPECT_DOUBLE_EQ(length_to_mpc_factor(LengthUnit::Auto, 3.085678e21, 100), 1e-3);
  EXPECT_DOUBLE_EQ(length_to_mpc_factor(LengthUnit::Auto, 3.085678e24, 1e5), 1.0);
  EXPECT_DOUBLE_EQ(length_to_mpc_factor(LengthUnit::Auto, 0, 20000), 1.0);
  EXPECT_DOUBLE_EQ(length_to_mpc_factor(LengthUnit::Auto, 0, 20001), 1e-3);
  EXPECT_DOUBLE_EQ(length_to_mpc_factor(LengthUnit::Kpc, 3.085678e24, 100), 1e-3);
}

TEST_F(Hdf5IoTest, BoxOverrideReplacesTheHeaderBox) {
  write_gadget_hdf5(path("snap"), spec_for(100.0), {10, 20, 30, 60, 70, 80});
  ParticleReadOptions options;
  options.box_override = 50;
  // A box that contradicts the header is refused unless forced (docs/conventions.md: Command line).
  EXPECT_EQ(error_of([&] { read(path("snap"), options); }).where(), "--box");
  options.override_header = true;
  const ParticleInput input = read(path("snap"), options);
  EXPECT_DOUBLE_EQ(input.info.box, 50);
  EXPECT_EQ(input.particles.pos, (std::vector<double>{10, 20, 30, 10, 20, 30}));
  EXPECT_EQ(input.info.n_wrapped, 1u);
}

// With --box or --length-unit given, a position outside [0, box) is an error naming the file and the
// row; without either (or with --override-header) it is wrapped.
TEST_F(Hdf5IoTest, PositionsOutsideAnOverriddenBoxAreRefused) {
  write_gadget_hdf5(path("snap"), spec_for(100.0), {10, 20, 30, 120, 5, 5});
  EXPECT_EQ(read(path("snap"), ParticleReadOptions()).info.n_wrapped, 1u);
  ParticleReadOptions options;
  options.box_override = 100;
  const Error outside = error_of([&] { read(path("snap"), options); });
  EXPECT_NE(outside.where().find("snap"), std::string::npos) << outside.where();
  EXPECT_NE(std::string(outside.what()).find("row 1"), std::string::npos) << outside.what();
  EXPECT_NE(std::string(outside.what()).find("outside the box [0, 100)"), std::string::npos) << outside.what();
  options.override_header = true;
  EXPECT_EQ(read(path("snap"), options).info.n_wrapped, 1u);
  ParticleReadOptions unit;
  unit.length_unit = LengthUnit::Mpc;  // the header's own unit: no contradiction, but the user's word
  EXPECT_EQ(error_of([&] { read(path("snap"), unit); }).where(), outside.where());
}

TEST_F(Hdf5IoTest, PieceAndStemNamesResolveToAllPieces) {
  const auto pos = random_positions(20, 10.0, 5);
  const auto files = write_gadget_hdf5(path("snap_005"), spec_for(10.0, 4), pos);
  for (const std::string& name : {path("snap_005"), path("snap_005.0.hdf5"), path("snap_005.3.hdf5"),
                                  path("snap_005.2"), path("snap_005.hdf5")})
    EXPECT_EQ(resolve_snapshot_pieces(name), files) << name;

  const auto single = write_gadget_hdf5(path("one"), spec_for(10.0), pos);
  EXPECT_EQ(resolve_snapshot_pieces(path("one")), single);
  EXPECT_EQ(resolve_snapshot_pieces(path("one.hdf5")), single);

  const Error missing = error_of([&] { resolve_snapshot_pieces(path("nothing")); });
  EXPECT_EQ(missing.where(), path("nothing"));
}

TEST_F(Hdf5IoTest, MassesDatasetGivesPerParticleMassesAndEffectiveNumber) {
  const auto pos = random_positions(6, 10.0, 6);
  write_gadget_hdf5(path("snap"), spec_for(10.0), pos);
  const std::string file = path("snap.hdf5");
  set_attribute(file, "Header", "MassTable", std::vector<double>(6, 0.0));
  const std::vector<double> masses = {1, 2, 3, 4, 5, 6};
  add_dataset(file, "PartType1/Masses", masses, {6}, H5T_IEEE_F32LE);

  const ParticleInput input = read(file);
  EXPECT_EQ(input.particles.mass, masses);
  EXPECT_DOUBLE_EQ(input.info.weights.n_effective(), 21.0 * 21.0 / 91.0);  // (Σm)^2 / Σm^2

  delete_link(file, "PartType1/Masses");
  add_dataset(file, "PartType1/Masses", std::vector<double>(6, 2.5), {6}, H5T_IEEE_F64LE);
  const ParticleInput equal = read(file);
  EXPECT_TRUE(equal.particles.mass.empty());
  EXPECT_DOUBLE_EQ(equal.info.weights.n_effective(), 6.0);
}

TEST_F(Hdf5IoTest, TwoTypesAreConcatenatedInTheOrderAskedWithTheirTableMasses) {
  write_gadget_hdf5(path("snap"), spec_for(10.0), {1, 1, 1, 2, 2, 2});
  const std::string file = path("snap.hdf5");
  add_dataset(file, "PartType0/Coordinates", std::vector<double>{5, 5, 5}, {1, 3}, H5T_IEEE_F64LE);
  set_attribute(file, "Header", "NumPart_ThisFile", std::vector<std::uint64_t>{1, 2, 0, 0, 0, 0});
  set_attribute(file, "Header", "NumPart_Total", std::vector<std::uint64_t>{1, 2, 0, 0, 0, 0});
  set_attribute(file, "Header", "MassTable", std::vector<double>{0.5, 1, 0, 0, 0, 0});

  ParticleReadOptions options;
  options.ptypes = {1, 0};
  const ParticleInput input = read(file, options);
  EXPECT_EQ(input.particles.pos, (std::vector<double>{1, 1, 1, 2, 2, 2, 5, 5, 5}));
  EXPECT_EQ(input.particles.mass, (std::vector<double>{1, 1, 0.5}));
  EXPECT_DOUBLE_EQ(input.info.weights.n_effective(), 2.5 * 2.5 / 2.25);
  EXPECT_EQ(input.info.n_total, 3u);
}

TEST_F(Hdf5IoTest, OutsideCoordinatesAreWrappedAndCounted) {
  const std::vector<double> pos = {-1, 5, 5, 5, 101, 5, 5, 5, 5, 250, -330, 99.5, 0, 0, 0};
  write_gadget_hdf5(path("snap"), spec_for(100.0), pos);
  const ParticleInput input = read(path("snap"));
  const std::vector<double> expected = {99, 5, 5, 5, 1, 5, 5, 5, 5, 50, 70, 99.5, 0, 0, 0};
  ASSERT_EQ(input.particles.pos.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(input.particles.pos[i], expected[i], 1e-12) << i;
  EXPECT_EQ(input.info.n_wrapped, 3u);
}

TEST_F(Hdf5IoTest, MissingPieceIsAnErrorNamingIt) {
  write_gadget_hdf5(path("snap"), spec_for(10.0, 4), random_positions(8, 10.0, 7));
  fs::remove(path("snap.2.hdf5"));
  const Error e = error_of([&] { read(path("snap")); });
  EXPECT_EQ(e.where(), path("snap.2.hdf5"));
  EXPECT_NE(std::string(e.what()).find("missing piece 2 of 4"), std::string::npos) << e.what();
}

TEST_F(Hdf5IoTest, PiecesWithDifferentBoxOrRedshiftAreRefused) {
  write_gadget_hdf5(path("snap"), spec_for(10.0, 3), random_positions(9, 10.0, 8));
  set_attribute(path("snap.1.hdf5"), "Header", "BoxSize", 20.0);
  Error e = error_of([&] { read(path("snap.0.hdf5")); });
  EXPECT_EQ(e.where(), path("snap.1.hdf5"));
  EXPECT_NE(std::string(e.what()).find("BoxSize"), std::string::npos);

  set_attribute(path("snap.1.hdf5"), "Header", "BoxSize", 10.0);
  set_attribute(path("snap.2.hdf5"), "Header", "Redshift", 0.0);
  e = error_of([&] { read(path("snap.0.hdf5")); });
  EXPECT_EQ(e.where(), path("snap.2.hdf5"));
  EXPECT_NE(std::string(e.what()).find("Redshift"), std::string::npos);
}

TEST_F(Hdf5IoTest, NumPartTotalDisagreeingWithThePiecesIsRefused) {
  write_gadget_hdf5(path("snap"), spec_for(10.0, 2), random_positions(9, 10.0, 9));
  set_attribute(path("snap.0.hdf5"), "Header", "NumPart_Total",
                std::vector<std::uint64_t>{0, 10, 0, 0, 0, 0});
  const Error e = error_of([&] { read(path("snap")); });
  EXPECT_EQ(e.where(), path("snap.0.hdf5"));
  EXPECT_NE(std::string(e.what()).find("NumPart_Total"), std::string::npos);
}

TEST_F(Hdf5IoTest, HighWordAddsToTheTotal) {
  write_gadget_hdf5(path("snap"), spec_for(10.0), random_positions(3, 10.0, 10));
  set_attribute(path("snap.hdf5"), "Header", "NumPart_Total_HighWord",
                std::vector<std::uint32_t>{0, 1, 0, 0, 0, 0});
  // 3 + 2^32 no longer matches NumPart_ThisFile = 3: proof that the high word is read.
  const Error e = error_of([&] { read(path("snap")); });
  EXPECT_NE(std::string(e.what()).find(std::to_string((1ULL << 32) + 3)), std::string::npos) << e.what();
}

TEST_F(Hdf5IoTest, HandMadeSnapshotNeedsOnlyTheBoxSize) {
  // Every Header attribute but BoxSize removed: the counts come from the datasets, the masses are
  // equal, the redshift 0, one file.
  write_gadget_hdf5(path("a"), spec_for(10.0), random_positions(4, 10.0, 11));
  for (const char* name : {"Redshift", "Time", "NumFilesPerSnapshot", "NumPart_ThisFile", "NumPart_Total",
                           "NumPart_Total_HighWord", "MassTable"})
    delete_attribute(path("a.hdf5"), "Header", name);
  ParticleInput input = read(path("a"));
  EXPECT_EQ(input.info.n_total, 4u);
  EXPECT_EQ(input.info.box, 10.0);
  EXPECT_EQ(input.info.redshift, 0.0);
  EXPECT_TRUE(input.particles.mass.empty());

  // Without BoxSize the one error names it and the way out; with --box the file reads.
  delete_attribute(path("a.hdf5"), "Header", "BoxSize");
  Error e = error_of([&] { read(path("a")); });
  EXPECT_EQ(e.where(), path("a.hdf5"));
  EXPECT_STREQ(e.what(), "missing Header/BoxSize (or give --box)");
  ParticleReadOptions options;
  options.box_override = 10.0;
  input = read(path("a"), options);
  EXPECT_EQ(input.info.n_total, 4u);
  EXPECT_EQ(input.info.box, 10.0);
}

TEST_F(Hdf5IoTest, MissingHeaderOrAttributeOrWrongShapeIsRefused) {
  Error e("");

  write_gadget_hdf5(path("b"), spec_for(10.0), random_positions(4, 10.0, 11));
  delete_link(path("b.hdf5"), "PartType1/Coordinates");
  e = error_of([&] { read(path("b")); });
  EXPECT_EQ(e.where(), path("b.hdf5"));
  EXPECT_STREQ(e.what(), "no dataset PartType1/Coordinates");

  add_dataset(path("b.hdf5"), "PartType1/Coordinates", std::vector<double>(8, 1.0), {4, 2}, H5T_IEEE_F64LE);
  e = error_of([&] { read(path("b")); });
  EXPECT_NE(std::string(e.what()).find("shape (4,2)"), std::string::npos) << e.what();

  write_gadget_hdf5(path("c"), spec_for(10.0), random_positions(4, 10.0, 11));
  delete_link(path("c.hdf5"), "Header");
  e = error_of([&] { read(path("c")); });
  EXPECT_EQ(e.where(), path("c.hdf5"));
}

TEST_F(Hdf5IoTest, NonFiniteCoordinateIsRefused) {
  auto pos = random_positions(5, 10.0, 12);
  pos[7] = std::numeric_limits<double>::quiet_NaN();
  write_gadget_hdf5(path("snap"), spec_for(10.0, 2), pos);
  const Error e = error_of([&] { read(path("snap")); });
  EXPECT_EQ(e.where(), path("snap.0.hdf5"));
  EXPECT_NE(std::string(e.what()).find("non-finite coordinate"), std::string::npos);

  pos[7] = 1;
  pos[14] = std::numeric_limits<double>::infinity();
  write_gadget_hdf5(path("snap"), spec_for(10.0, 2), pos);
  EXPECT_EQ(error_of([&] { read(path("snap")); }).where(), path("snap.1.hdf5"));
}

TEST_F(Hdf5IoTest, ZeroParticlesOfTheSelectedTypeIsRefused) {
  write_gadget_hdf5(path("empty"), spec_for(10.0), {});
  Error e = error_of([&] { read(path("empty")); });
  EXPECT_EQ(e.where(), path("empty"));
  EXPECT_NE(std::string(e.what()).find("no particles"), std::string::npos);

  write_gadget_hdf5(path("snap"), spec_for(10.0), random_positions(3, 10.0, 13));
  ParticleReadOptions gas;
  gas.ptypes = {0};
  e = error_of([&] { read(path("snap"), gas); });
  EXPECT_NE(std::string(e.what()).find("no particles of type 0"), std::string::npos);
}

TEST_F(Hdf5IoTest, FilesThatAreNotSnapshotsAreRefused) {
  write_bytes(path("text.hdf5"), "this is not a snapshot\n");
  write_bytes(path("empty.hdf5"), "");
  write_gadget_hdf5(path("whole"), spec_for(10.0), random_positions(200, 10.0, 14));
  const auto size = fs::file_size(path("whole.hdf5"));
  fs::copy_file(path("whole.hdf5"), path("truncated.hdf5"));
  fs::resize_file(path("truncated.hdf5"), size / 2);

  for (const std::string name : {"text.hdf5", "empty.hdf5", "truncated.hdf5"}) {
    const Error e = error_of([&] { read(path(name)); });
    EXPECT_EQ(e.where(), path(name));
    EXPECT_NE(e.message().find(name), std::string::npos);
    EXPECT_THROW(detect_format(path(name)), Error) << name;
  }
}

TEST_F(Hdf5IoTest, DetectFormatLooksAtTheContent) {
  write_gadget_hdf5(path("snap"), spec_for(10.0, 2), random_positions(4, 10.0, 15));
  EXPECT_EQ(detect_format(path("snap.1.hdf5")), InputFormat::GadgetHdf5);
  EXPECT_EQ(detect_format(path("snap")), InputFormat::GadgetHdf5);

  write_mesh_hdf5(path("mesh.h5"), "fields/delta", 4, 10.0, std::vector<double>(64, 0.0), true);
  EXPECT_EQ(detect_format(path("mesh.h5")), InputFormat::MeshHdf5);
  EXPECT_EQ(detect_format(path("mesh.h5"), "fields/delta"), InputFormat::MeshHdf5);
  EXPECT_THROW(detect_format(path("mesh.h5"), "rho"), Error);

  const std::string le256("\x00\x01\x00\x00", 4), be256("\x00\x00\x01\x00", 4), le8("\x08\x00\x00\x00", 4);
  write_bytes(path("g_le"), le256 + std::string(256, '\0') + le256);
  write_bytes(path("g_be"), be256 + std::string(256, '\0') + be256);
  write_bytes(path("g_format2"), le8 + "HEAD" + std::string(8, '\0'));
  for (const char* name : {"g_le", "g_be", "g_format2"})
    EXPECT_EQ(detect_format(path(name)), InputFormat::Gadget) << name;

  write_bytes(path("other"), std::string("\x07\x00\x00\x00 more", 9));
  const Error e = error_of([&] { detect_format(path("other")); });
  EXPECT_EQ(e.where(), path("other"));
  EXPECT_STREQ(e.what(), "not a recognised snapshot, catalogue or mesh file");

  h5::Id plain = h5::create_file(path("plain.h5"));
  h5::close_file(plain, path("plain.h5"));
  EXPECT_THROW(detect_format(path("plain.h5")), Error);
  EXPECT_EQ(error_of([&] { detect_format(path("absent")); }).where(), path("absent"));
}

// --- meshes ----------------------------------------------------------------------------------

TEST_F(Hdf5IoTest, MeshRoundTripIntoThePaddedSlab) {
  const int n = 6;
  std::vector<double> values(n * n * n);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  for (const bool single : {false, true}) {
    const std::string file = path(single ? "mesh_f.h5" : "mesh_d.h5");
    write_mesh_hdf5(file, "delta", n, 80.0, values, single, 2.0);
    const MeshInfo info = read_mesh_info(file, "", MPI_COMM_SELF);
    EXPECT_EQ(info.dataset, "delta");
    EXPECT_EQ(info.ngrid, n);
    EXPECT_DOUBLE_EQ(info.box, 80.0);
    EXPECT_DOUBLE_EQ(info.redshift, 2.0);

    SlabField<double> field(make_slab_layout(n, MPI_COMM_SELF));
    read_mesh_slab(info, field, MPI_COMM_SELF);
    const SlabLayout& layout = field.layout();
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) {
          const double expected = values[static_cast<std::size_t>((x * n + y) * n + z)];
          EXPECT_EQ(field.real()[layout.real_index(x, y, z)], single ? as_float(expected) : expected);
        }
  }
}

TEST_F(Hdf5IoTest, BadMeshesAreRefused) {
  EXPECT_THROW(write_mesh_hdf5(path("odd.h5"), "delta", 5, 10.0, std::vector<double>(125, 0.0), false),
               Error);
  EXPECT_FALSE(fs::exists(path("odd.h5")));
  {
    const h5::Id file = h5::create_file(path("odd.h5"));
    const std::vector<double> zeros(125, 0.0);
    h5::write_dataset(file.get(), "delta", zeros.data(), {5, 5, 5}, H5T_IEEE_F64LE, path("odd.h5"));
    h5::write_attribute(file.get(), "BoxSize", 10.0, path("odd.h5"));
  }
  EXPECT_EQ(error_of([&] { read_mesh_info(path("odd.h5"), "", MPI_COMM_SELF); }).where(), path("odd.h5"));

  write_mesh_hdf5(path("mesh.h5"), "delta", 4, 10.0, std::vector<double>(64, 0.0), false);
  delete_attribute(path("mesh.h5"), "delta", "BoxSize");
  EXPECT_DOUBLE_EQ(read_mesh_info(path("mesh.h5"), "delta", MPI_COMM_SELF).box, 10.0);  // from the root
  delete_attribute(path("mesh.h5"), "/", "BoxSize");
  EXPECT_THROW(read_mesh_info(path("mesh.h5"), "delta", MPI_COMM_SELF), Error);
  EXPECT_THROW(read_mesh_info(path("mesh.h5"), "rho", MPI_COMM_SELF), Error);

  std::vector<double> values(64, 0.0);
  values[37] = std::numeric_limits<double>::quiet_NaN();
  write_mesh_hdf5(path("nan.h5"), "delta", 4, 10.0, values, false);
  const MeshInfo info = read_mesh_info(path("nan.h5"), "", MPI_COMM_SELF);
  SlabField<double> field(make_slab_layout(4, MPI_COMM_SELF));
  const Error e = error_of([&] { read_mesh_slab(info, field, MPI_COMM_SELF); });
  EXPECT_EQ(e.where(), path("nan.h5"));
  EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
}

// --- measurement files -----------------------------------------------------------------------

Measurement example_measurement() {
  Measurement m;
  m.box_size = 1600;
  m.ngrid = 64;
  m.n_particles = 5000000000ULL;
  m.mas = "cic";
  m.interlacing = true;
  m.dk = 3;
  m.kmin = 0.0058;
  m.kmax = 0.12;
  m.shot_noise = 0.8192;
  m.shot_noise_mode = "poisson";
  m.redshift = 1;
  m.input = "snap_005";
  m.n_ranks = 3;
  m.version = "0.1.0";
  m.fnl = 100;
  m.seed = 7;
  m.options = {{"mas", "cic"}, {"dk", "3"}, {"input", "snap_005"}};
  m.power().k_lo = {0.1, 0.2, 0.3};
  m.power().k_hi = {0.2, 0.3, 0.4};
  m.power().k_center = {0.15, 0.25, 0.35};
  m.power().k_eff = {0.151, 0.252, 0.353};
  m.power().P = {1e4, 5e3, 2e3};
  m.power().n_modes = {10, 40, 9000000000LL};
  BispectrumTable& b = m.bispectrum();
  b.i1 = {0, 1};
  b.i2 = {0, 1};
  b.i3 = {0, 2};
  b.k1 = {0.15, 0.25};
  b.k2 = {0.15, 0.25};
  b.k3 = {0.15, 0.35};
  b.k1_eff = {0.16, 0.26};
  b.k2_eff = {0.17, 0.27};
  b.k3_eff = {0.18, 0.36};
  b.cos12_eff = {-0.5, -0.02};
  b.ntri = {123, 8000000000LL};
  b.B = {1e8, -2e7};
  b.B_shot = {1e3, 2e3};
  b.Q = {0.3, -0.1};
  b.P_k1 = {1e4, 5e3};
  b.P_k2 = {1e4, 5e3};
  b.P_k3 = {1e4, 2e3};
  b.var_gauss = {1e14, 3e13};
  return m;
}

void expect_same(const Measurement& a, const Measurement& b) {
  EXPECT_EQ(a.box_size, b.box_size);
  EXPECT_EQ(a.ngrid, b.ngrid);
  EXPECT_EQ(a.n_particles, b.n_particles);
  EXPECT_EQ(a.mas, b.mas);
  EXPECT_EQ(a.interlacing, b.interlacing);
  EXPECT_EQ(a.dk, b.dk);
  EXPECT_EQ(a.kmin, b.kmin);
  EXPECT_EQ(a.kmax, b.kmax);
  EXPECT_EQ(a.shot_noise, b.shot_noise);
  EXPECT_EQ(a.shot_noise_mode, b.shot_noise_mode);
  EXPECT_EQ(a.redshift, b.redshift);
  EXPECT_EQ(a.input, b.input);
  EXPECT_EQ(a.n_ranks, b.n_ranks);
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.fnl, b.fnl);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.options, b.options);
  EXPECT_EQ(a.power().k_lo, b.power().k_lo);
  EXPECT_EQ(a.power().k_hi, b.power().k_hi);
  EXPECT_EQ(a.power().k_center, b.power().k_center);
  EXPECT_EQ(a.power().k_eff, b.power().k_eff);
  EXPECT_EQ(a.power().P, b.power().P);
  EXPECT_EQ(a.power().n_modes, b.power().n_modes);
  const BispectrumTable &x = a.bispectrum(), &y = b.bispectrum();
  testing::expect_same_triangle_rows(x, y);
  EXPECT_EQ(x.B, y.B);
  EXPECT_EQ(x.B_shot, y.B_shot);
  EXPECT_EQ(x.Q, y.Q);
  EXPECT_EQ(x.P_k1, y.P_k1);
  EXPECT_EQ(x.P_k2, y.P_k2);
  EXPECT_EQ(x.P_k3, y.P_k3);
  EXPECT_EQ(x.var_gauss, y.var_gauss);
}

TEST_F(Hdf5IoTest, MeasurementRoundTripWithSpecNamesAndTypes) {
  const Measurement m = example_measurement();
  const std::string file = path("out.h5");
  write_measurement_hdf5(m, file, false);
  expect_same(read_measurement_hdf5(file), m);
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out.h5"});

  const h5::Id h = h5::open_file(file);
  for (const char* name :
       {"box_size", "ngrid", "n_particles", "mas", "interlacing", "dk", "kmin", "kmax", "shot_noise",
        "redshift", "input", "n_ranks", "version", "fnl", "seed", "shot_noise_mode"})
    EXPECT_TRUE(h5::has_attribute(h.get(), name)) << name;
  const auto type_of = [&](const char* name) {
    const h5::Id d = h5::open_dataset(h.get(), name, file);
    const h5::Id t(H5Dget_type(d.get()), H5Tclose);
    return std::make_pair(H5Tget_class(t.get()), H5Tget_size(t.get()));
  };
  EXPECT_EQ(type_of("bispectrum/i1"), std::make_pair(H5T_INTEGER, std::size_t{4}));
  EXPECT_EQ(type_of("bispectrum/ntri"), std::make_pair(H5T_INTEGER, std::size_t{8}));
  EXPECT_EQ(type_of("power/n_modes"), std::make_pair(H5T_INTEGER, std::size_t{8}));
  EXPECT_EQ(type_of("bispectrum/cos12_eff"), std::make_pair(H5T_FLOAT, std::size_t{8}));
  EXPECT_EQ(h5::read_attribute_integer(h.get(), "interlacing", "", file), 1);

  Measurement without_labels = m;
  without_labels.fnl.reset();
  without_labels.seed.reset();
  write_measurement_hdf5(without_labels, path("plain.h5"), false);
  const Measurement back = read_measurement_hdf5(path("plain.h5"));
  EXPECT_FALSE(back.fnl || back.seed);
}

// A file written before the leg powers were renamed (docs/conventions.md: Output file, renamed
// columns) has them as bispectrum/P1 P2 P3: they are read as P_k1 P_k2 P_k3.
TEST_F(Hdf5IoTest, LegPowersOfFilesBeforeTheRenameAreReadUnderTheirFormerNames) {
  const Measurement m = example_measurement();
  const std::string file = path("before_rename.h5");
  write_measurement_hdf5(m, file, false);
  {
    const h5::Id h(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(h.get(), 0);
    for (const char* k : {"1", "2", "3"})
      ASSERT_GE(H5Lmove(h.get(), (std::string("bispectrum/P_k") + k).c_str(), h.get(),
                        (std::string("bispectrum/P") + k).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                0);
  }
  const Measurement back = read_measurement_hdf5(file);
  expect_same(back, m);
  EXPECT_EQ(back.bispectrum().P_k3, (std::vector<double>{1e4, 2e3}));
}

TEST_F(Hdf5IoTest, MeasurementIsNotClobberedWithoutOverwrite) {
  const std::string file = path("out.h5");
  Measurement m = example_measurement();
  write_measurement_hdf5(m, file, false);
  m.ngrid = 128;
  const Error e = error_of([&] { write_measurement_hdf5(m, file, false); });
  EXPECT_EQ(e.where(), file);
  EXPECT_EQ(read_measurement_hdf5(file).ngrid, 64);
  write_measurement_hdf5(m, file, true);
  EXPECT_EQ(read_measurement_hdf5(file).ngrid, 128);

  write_measurement_text(m, path("out.txt"), false);
  EXPECT_EQ(error_of([&] { write_measurement_text(m, path("out.txt"), false); }).where(), path("out.txt"));
  write_measurement_text(m, path("out.txt"), true);
  EXPECT_EQ(directory_listing(), (std::vector<std::string>{"out.h5", "out.power.txt", "out.txt"}));
}

TEST_F(Hdf5IoTest, TextTablesAreRefusedTogether) {
  // An existing power table alone refuses the pair: neither file is written.
  const Measurement m = example_measurement();
  { std::ofstream(path("t.power.txt")) << "previous\n"; }
  EXPECT_EQ(error_of([&] { write_measurement_text(m, path("t.txt"), false); }).where(), path("t.power.txt"));
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"t.power.txt"});
  EXPECT_EQ(power_table_path("bk.txt"), "bk.power.txt");
  EXPECT_EQ(power_table_path("runs/z0.table"), "runs/z0.table.power.txt");
  EXPECT_EQ(power_table_path(".txt"), ".txt.power.txt");
}

TEST_F(Hdf5IoTest, FailedMeasurementWriteLeavesNoTemporary) {
  Measurement m = example_measurement();
  m.options.emplace_back("", "an attribute without a name cannot be written");
  EXPECT_THROW(write_measurement_hdf5(m, path("out.h5"), false), Error);
  EXPECT_TRUE(directory_listing().empty());

  m = example_measurement();
  m.bispectrum().Q.pop_back();
  EXPECT_THROW(write_measurement_hdf5(m, path("out.h5"), false), Error);
  EXPECT_THROW(write_measurement_text(m, path("out.txt"), false), Error);
  EXPECT_TRUE(directory_listing().empty());
}

// A spectrum that would land in a group no reader looks for (a stray one-input key in a measurement of
// several inputs, an axis without --rsd-axis all, two of one name) is refused before anything is written.
TEST_F(Hdf5IoTest, SpectraThatDoNotFitTheLayoutAreRefused) {
  Measurement m = example_measurement();
  m.power(SpectrumKey("A", "x")) = m.power();
  EXPECT_NE(error_of([&] { write_measurement_hdf5(m, path("out.h5"), false); }).message().find("power_los_x"),
            std::string::npos);
  m.los = "all";
  EXPECT_NE(error_of([&] { write_measurement_hdf5(m, path("out.h5"), false); }).message().find("bispectrum_los_x"),
            std::string::npos);
  for (const char* axis : {"x", "y", "z"}) {
    m.power(SpectrumKey("A", axis)) = m.power();
    m.bispectrum(SpectrumKey("A", axis)) = m.bispectrum();
  }
  m.power(SpectrumKey("A", "y")).P[0] = 7;
  write_measurement_hdf5(m, path("axes.h5"), false);
  const Measurement axes = read_measurement_hdf5(path("axes.h5"));
  EXPECT_EQ(axes.power(SpectrumKey("A", "x")).P, m.power().P);
  EXPECT_EQ(axes.power(SpectrumKey("A", "y")).P[0], 7);

  Measurement cross = example_measurement();
  for (const char* letter : {"A", "B"}) {
    InputSummary in;
    in.letter = letter;
    in.input = std::string(letter) + ".hdf5";
    cross.inputs.push_back(in);
  }
  cross.power_spectra.front().key = "AB";
  cross.bispectra.front().key = "AAB";
  write_measurement_hdf5(cross, path("cross.h5"), false);
  cross.power();  // a one-input spectrum, added by the non-const accessor
  EXPECT_NE(error_of([&] { write_measurement_hdf5(cross, path("stray.h5"), false); }).message().find("power_A:"),
            std::string::npos);
  cross.power_spectra.back().key = "AB";
  EXPECT_NE(error_of([&] { write_measurement_hdf5(cross, path("twice.h5"), false); }).message().find("two spectra"),
            std::string::npos);
  cross.power_spectra.back().key = "AC";
  EXPECT_THROW(write_measurement_text(cross, path("unknown.txt"), false), Error);
  EXPECT_EQ(directory_listing(), (std::vector<std::string>{"axes.h5", "cross.h5"}));
}

// Every line of `file`.
std::vector<std::string> lines_of(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST_F(Hdf5IoTest, TextTablesHaveHeaderColumnsAndRows) {
  // One table per file, as numpy.loadtxt needs: '#' lines, then rows with as many fields as the
  // `# columns:` line names, and nothing else.
  const Measurement m = example_measurement();
  write_measurement_text(m, path("out.txt"), false);
  for (const auto& [file, columns, rows] :
       {std::tuple<std::string, std::string, std::size_t>{
            "out.txt", "i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q P_k1 P_k2 P_k3 var_gauss",
            2},
        {"out.power.txt", "k_lo k_hi k_center k_eff P n_modes", 3}}) {
    const std::vector<std::string> lines = lines_of(path(file));
    std::size_t header = 0, data = 0;
    for (const std::string& line : lines) {
      if (line.rfind("#", 0) == 0) {
        ASSERT_EQ(data, 0u) << file << ": a '#' line after the rows: " << line;
        ++header;
        continue;
      }
      std::istringstream fields(line);
      std::size_t n = 0;
      for (std::string field; fields >> field;) ++n;
      EXPECT_EQ(n, std::count(columns.begin(), columns.end(), ' ') + 1u) << file << ": " << line;
      ++data;
    }
    EXPECT_EQ(data, rows) << file;
    ASSERT_GE(header, 2u);
    EXPECT_EQ(lines[header - 1], "# columns: " + columns) << file;
    EXPECT_NE(std::find(lines.begin(), lines.end(), "# box_size = 1600"), lines.end()) << file;
    EXPECT_NE(std::find(lines.begin(), lines.end(), "# fnl = 100"), lines.end()) << file;
  }

  const std::vector<std::string> triangles = lines_of(path("out.txt"));
  std::istringstream row(triangles[triangles.size() - 1]);
  int i1 = 0, i2 = 0, i3 = 0;
  double k[7];
  long long ntri = 0;
  double rest[7];
  row >> i1 >> i2 >> i3;
  for (double& v : k) row >> v;
  row >> ntri;
  for (double& v : rest) row >> v;
  ASSERT_FALSE(row.fail());
  EXPECT_EQ(i3, 2);
  EXPECT_DOUBLE_EQ(k[6], -0.02);
  EXPECT_EQ(ntri, 8000000000LL);
  EXPECT_DOUBLE_EQ(rest[0], -2e7);

  const std::vector<std::string> power = lines_of(path("out.power.txt"));
  std::istringstream last(power.back());
  double p[5];
  long long modes = 0;
  for (double& v : p) last >> v;
  last >> modes;
  EXPECT_DOUBLE_EQ(p[4], 2e3);
  EXPECT_EQ(modes, 9000000000LL);
}

}  // namespace
}  // namespace bispec
