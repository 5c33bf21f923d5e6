// The power spectra alone (docs/conventions.md: Power only): mesh files through `measure` with and
// without the bispectrum on 1, 2, … ranks (sub-communicators of the world). Every power column of
// every group is the full run's to the last bit, for one input with its multipoles and for three
// inputs' auto and cross P and P_ell; the file has no bispectrum group, says so at its root, and no
// triangle cache is written.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <variant>

#include "bispec/core/hdf5_handle.hpp"
#include "bispec/estimate/columns.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

constexpr int kN = 24;
constexpr double kBox = 250.0;

// Every column of the power group, bit for bit (the multipoles' present in `full`).
void expect_same_power(const PowerSpectrumTable& full, const PowerSpectrumTable& alone, const std::string& group) {
  ASSERT_GT(full.size(), 3u) << group;
  for (const Column<PowerSpectrumTable>& c : power_columns())
    std::visit([&](auto member) { EXPECT_EQ(alone.*member, full.*member) << group << " column " << c.name; },
               c.member);
  EXPECT_EQ(alone.multipoles, full.multipoles) << group << " multipole columns";
}

// The groups and root attributes of the power-only file: power groups alone, bispectrum_measured = 0.
void expect_power_groups_only(const std::string& path, bool several) {
  const h5::Id file = h5::open_file(path);
  EXPECT_EQ(h5::read_attribute_integer(file.get(), "bispectrum_measured", "", path), 0);
  EXPECT_FALSE(h5::has_attribute(file.get(), "shell_grid"));
  EXPECT_FALSE(h5::has_attribute(file.get(), "combinations"));
  EXPECT_FALSE(h5::is_group(file.get(), "bispectrum"));
  for (const char* name : {"bispectrum_AAA", "bispectrum_AAB", "bispectrum_ABC"})
    EXPECT_FALSE(h5::is_group(file.get(), name)) << name;
  EXPECT_EQ(h5::is_group(file.get(), "power"), !several);
  EXPECT_EQ(h5::is_group(file.get(), "power_AB"), several);
}

// `p` measured with the bispectrum (counts cached in `cache`) and without (its own cache folder,
// which must stay empty); the two as read back from their files, on rank 0.
struct Pair {
  Measurement full, alone;
};
Pair measure_both(MeasureParams p, const std::string& dir, const std::string& name, MPI_Comm comm) {
  p.quiet = true;
  p.dk = 2;
  p.cache_dir = dir + "/cache_full";
  p.output = dir + "/" + name + "_full.h5";
  run_measure(p, comm);
  p.bispectrum = false;
  p.cache_dir = dir + "/cache_" + name;
  p.output = dir + "/" + name + "_alone.h5";
  p.text = dir + "/" + name + "_alone.txt";
  run_measure(p, comm);
  Pair both;
  if (testing::rank_of(comm) != 0) return both;
  namespace fs = std::filesystem;
  EXPECT_TRUE(!fs::exists(p.cache_dir) || fs::is_empty(p.cache_dir)) << "a power-only run wrote into its cache";
  EXPECT_FALSE(fs::exists(p.text)) << "a power-only run wrote a triangle table";
  EXPECT_TRUE(fs::exists(power_table_path(p.text)));
  expect_power_groups_only(p.output, p.n_inputs() > 1);
  both.full = read_measurement_hdf5(dir + "/" + name + "_full.h5");
  both.alone = read_measurement_hdf5(p.output);
  return both;
}

TEST(PowerOnly, EqualsTheFullRunsPowerAtEveryRankCount) {
  const int rank = testing::rank_of(MPI_COMM_WORLD), size = testing::size_of(MPI_COMM_WORLD);
  const std::string dir = testing::shared_temp_dir("bispec_power_only", MPI_COMM_WORLD);
  const std::string names[3] = {dir + "/a.h5", dir + "/b.h5", dir + "/c.h5"};
  for (int k = 0; k < 3; ++k)
    if (rank == 0)
      write_mesh_hdf5(names[k], "delta", kN, kBox, testing::quadratic_field(41 + static_cast<unsigned>(k), kN, 0.5),
                      false, 1.0);
  MPI_Barrier(MPI_COMM_WORLD);

  for (int s = 1; s <= size; ++s) {
    MPI_Comm sub = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, rank < s ? 0 : MPI_UNDEFINED, rank, &sub);
    if (sub == MPI_COMM_NULL) continue;
    const std::string tag = std::to_string(s);
    MeasureParams one;
    one.input = names[0];
    one.multipoles = {0, 2, 4};
    one.los = 0;
    const Pair auto_power = measure_both(one, dir, "one" + tag, sub);
    MeasureParams three = one;
    three.more_inputs[0].input = names[1];
    three.more_inputs[1].input = names[2];
    const Pair cross = measure_both(three, dir, "three" + tag, sub);
    MPI_Comm_free(&sub);
    if (rank != 0) continue;
    SCOPED_TRACE(tag + " rank(s)");

    EXPECT_TRUE(auto_power.full.bispectrum_measured);
    EXPECT_FALSE(auto_power.alone.bispectrum_measured);
    EXPECT_GT(auto_power.full.bispectrum().size(), 3u);
    EXPECT_EQ(auto_power.alone.bispectrum().size(), 0u);
    ASSERT_FALSE(power_multipole(auto_power.full.power(), 4).empty());
    expect_same_power(auto_power.full.power(), auto_power.alone.power(), "power");

    ASSERT_EQ(cross.full.power_spectra.size(), 6u);  // AA AB AC BB BC CC
    ASSERT_EQ(cross.alone.power_spectra.size(), 6u);
    EXPECT_EQ(cross.alone.bispectra.size(), 0u);
    EXPECT_EQ(cross.alone.inputs.size(), 3u);
    for (std::size_t g = 0; g < cross.full.power_spectra.size(); ++g) {
      EXPECT_EQ(cross.alone.power_spectra[g].key.letters, cross.full.power_spectra[g].key.letters);
      expect_same_power(cross.full.power_spectra[g].table, cross.alone.power_spectra[g].table,
                        "power_" + cross.full.power_spectra[g].key.letters);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace bispec
