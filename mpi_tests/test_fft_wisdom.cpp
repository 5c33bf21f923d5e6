// Measured shell-FFT plans (the pruned shell transforms) with FFTW wisdom on disk: the
// wisdom is written on the first plan and read on the next, plans made from it give the same
// transform, and a damaged wisdom file is ignored with a note and replaced.
#include <fftw3.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "mpi_test_support.hpp"
#include "test_fields.hpp"

namespace bispec {
namespace {

constexpr int kN = 16;

template <class T>
void forget_wisdom() {
  if constexpr (std::is_same_v<T, float>) fftwf_forget_wisdom();
  else fftw_forget_wisdom();
}

template <class T>
int import_wisdom_file(const std::string& file) {
  if constexpr (std::is_same_v<T, float>) return fftwf_import_wisdom_from_filename(file.c_str());
  else return fftw_import_wisdom_from_filename(file.c_str());
}

// Hermitian modes of a smooth random field, from an ESTIMATE forward transform.
template <class T>
SlabField<T> example_modes(const SlabLayout& l) {
  SlabField<T> f(l);
  f.fill_zero();
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl)
    for (int y = 0; y < kN; ++y)
      for (int z = 0; z < kN; ++z)
        f.real()[(xl * kN + y) * l.nz_padded() + z] = static_cast<T>(
            testing::quadratic_field_value(3, kN, static_cast<int>(l.local_0_start + xl), y, z, 0.3));
  SlabFft<T> fft(f, MPI_COMM_WORLD, FFTW_ESTIMATE);
  fft.forward(f);
  return f;
}

// Every band of a shell transform: this grid's transforms are not pruned.
constexpr int kFullBand = kN / 2 + 1;

// The whole real field of FFTW-MPI's full inverse transform of `modes`, estimated: the reference
// every shell transform is compared with.
template <class T>
std::vector<double> reference_inverse(const SlabField<T>& modes) {
  const SlabLayout& l = modes.layout();
  SlabField<T> f(l);
  const SlabFft<T> fft(f, MPI_COMM_WORLD, FFTW_ESTIMATE, FftDirections::InverseOnly);
  std::memcpy(f.real(), modes.real(), modes.size() * sizeof(T));
  fft.inverse(f);
  return testing::gather_real_field(f, testing::slab_pencil(l), MPI_COMM_WORLD);
}

template <class T>
std::vector<double> inverse_of(const PrunedShellFft<T>& fft, const SlabField<T>& modes) {
  const SlabLayout& l = modes.layout();
  SlabField<T> f(l);
  std::memcpy(f.real(), modes.real(), modes.size() * sizeof(T));
  fft.inverse(f, kFullBand);
  return testing::gather_real_field(
      f, [&fft](std::ptrdiff_t r) { return fft.pencil_of_row(r); }, MPI_COMM_WORLD);
}

void expect_close(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  double scale = 0;
  for (const double v : b) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], tolerance * scale) << "element " << i;
}

bool exists_on_root(const std::string& file) {
  int exists = testing::rank_of(MPI_COMM_WORLD) == 0 ? static_cast<int>(::access(file.c_str(), R_OK) == 0) : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return exists != 0;
}

// Removes the folder, also on failure.
struct WisdomFolder {
  std::string dir = testing::shared_temp_dir("bispec_wisdom", MPI_COMM_WORLD);
  ~WisdomFolder() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (testing::rank_of(MPI_COMM_WORLD) == 0 && !dir.empty()) std::filesystem::remove_all(dir);
  }
};

template <class T>
void round_trip(const char* precision, double tolerance) {
  WisdomFolder folder;
  ASSERT_FALSE(folder.dir.empty());
  FftPlanning planning;
  planning.wisdom_dir = folder.dir + "/cache/nested";  // created on demand
  planning.measure_from = planning.measure_c2r_from = 0;  // measure even this small grid
  planning.quiet = true;
  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  const SlabField<T> modes = example_modes<T>(layout);
  const std::vector<double> reference = reference_inverse(modes);

  forget_wisdom<T>();
  const std::vector<double> measured =
      inverse_of(PrunedShellFft<T>(layout, MPI_COMM_WORLD, {kFullBand, 2}, planning), modes);
  const std::string file = fft_wisdom_file(planning.wisdom_dir, precision, testing::size_of(MPI_COMM_WORLD));
  ASSERT_TRUE(exists_on_root(file)) << file;
  expect_close(measured, reference, tolerance);

  // Planned again from the file alone: the same plan, so the very same values.
  forget_wisdom<T>();
  const std::vector<double> from_wisdom =
      inverse_of(PrunedShellFft<T>(layout, MPI_COMM_WORLD, {kFullBand, 2}, planning), modes);
  EXPECT_EQ(from_wisdom, measured);
  forget_wisdom<T>();
}

TEST(FftWisdom, PlansFromStoredWisdomGiveTheSameResultsDouble) { round_trip<double>("double", 1e-12); }
TEST(FftWisdom, PlansFromStoredWisdomGiveTheSameResultsFloat) { round_trip<float>("float", 1e-5); }

TEST(FftWisdom, DamagedWisdomFileIsIgnoredWithANoteAndReplaced) {
  WisdomFolder folder;
  ASSERT_FALSE(folder.dir.empty());
  const bool root = testing::rank_of(MPI_COMM_WORLD) == 0;
  FftPlanning planning;
  planning.wisdom_dir = folder.dir;
  planning.measure_from = planning.measure_c2r_from = 0;
  const std::string file = fft_wisdom_file(folder.dir, "double", testing::size_of(MPI_COMM_WORLD));
  if (root) std::ofstream(file) << "(fftw-3.3.10 fftw_wisdom #x0 not wisdom at all\n";
  MPI_Barrier(MPI_COMM_WORLD);

  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  const SlabField<double> modes = example_modes<double>(layout);
  const std::vector<double> reference = reference_inverse(modes);
  forget_wisdom<double>();
  if (root) ::testing::internal::CaptureStdout();
  const PrunedShellFft<double> fft(layout, MPI_COMM_WORLD, {kFullBand}, planning);
  if (root) {
    const std::string printed = ::testing::internal::GetCapturedStdout();
    EXPECT_NE(printed.find("note: ignoring the FFTW wisdom file " + file), std::string::npos) << printed;
  }
  expect_close(inverse_of(fft, modes), reference, 1e-12);
  // The damaged file was replaced by readable wisdom.
  forget_wisdom<double>();
  int readable = root ? import_wisdom_file<double>(file) : 1;
  MPI_Bcast(&readable, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(readable);
  forget_wisdom<double>();
}

TEST(FftWisdom, WithoutAWisdomFolderShellTransformsArePlannedWithoutFiles) {
  WisdomFolder folder;
  ASSERT_FALSE(folder.dir.empty());
  FftPlanning planning;
  planning.measure_from = planning.measure_c2r_from = 0;  // measured, nowhere to keep the wisdom
  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  const SlabField<double> modes = example_modes<double>(layout);
  const std::vector<double> reference = reference_inverse(modes);
  expect_close(inverse_of(PrunedShellFft<double>(layout, MPI_COMM_WORLD, {kFullBand}, planning), modes), reference,
               1e-12);
  EXPECT_FALSE(exists_on_root(fft_wisdom_file(folder.dir, "double", testing::size_of(MPI_COMM_WORLD))));
}

// The planning is the transform's own, not the process's: two transforms alive at once, one with a
// wisdom folder and one without, each keeps its setting (a process-wide setting made for the first
// would have written the second's wisdom too, or neither's).
TEST(FftWisdom, EachTransformIsPlannedAsItsPlanningSays) {
  WisdomFolder folder;
  ASSERT_FALSE(folder.dir.empty());
  FftPlanning with_folder;
  with_folder.wisdom_dir = folder.dir + "/a";
  with_folder.measure_from = with_folder.measure_c2r_from = 0;
  with_folder.quiet = true;
  FftPlanning other = with_folder;
  other.wisdom_dir = folder.dir + "/b";
  const SlabLayout layout = make_slab_layout(kN, MPI_COMM_WORLD);
  const SlabField<float> modes = example_modes<float>(layout);
  const std::vector<double> reference = reference_inverse(modes);
  const int ranks = testing::size_of(MPI_COMM_WORLD);
  forget_wisdom<float>();
  const PrunedShellFft<float> first(layout, MPI_COMM_WORLD, {kFullBand}, with_folder);
  forget_wisdom<float>();
  const PrunedShellFft<float> unsaved(layout, MPI_COMM_WORLD, {kFullBand, 2}, FftPlanning());
  forget_wisdom<float>();
  const PrunedShellFft<float> second(layout, MPI_COMM_WORLD, {kFullBand, 3}, other);
  EXPECT_TRUE(exists_on_root(fft_wisdom_file(with_folder.wisdom_dir, "float", ranks)));
  EXPECT_TRUE(exists_on_root(fft_wisdom_file(other.wisdom_dir, "float", ranks)));
  for (const PrunedShellFft<float>* fft : {&first, &unsaved, &second})
    expect_close(inverse_of(*fft, modes), reference, 1e-5);
  forget_wisdom<float>();
}

}  // namespace
}  // namespace bispec
