// The member files `bispec fisher` takes from a folder (docs/fisher.md): a suite's results tree gives
// its real-space members members/rR_fnlF/zZ.h5 only.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bispec/fisher/run_fisher.hpp"
#include "temp_dir_test.hpp"

namespace bispec {
namespace {

class FisherInputs : public testing::TempDirTest {
 protected:
  FisherInputs() : TempDirTest("bispec_fisher_inputs") {}
  void touch(const std::string& name) {
    std::filesystem::create_directories(std::filesystem::path(path(name)).parent_path());
    std::ofstream(path(name)) << "x";
  }
};

TEST_F(FisherInputs, SuiteTreeGivesRealSpaceMembersOnly) {
  for (const char* member : {"members/r1_fnl0", "members/r1_fnl+100", "members/r1_fnl-100"})
    for (const char* file : {"/z0.h5", "/z0.5.h5", "/z0.rsd_x.h5", "/z0.5.rsd_all.h5", "/linear_z0.h5",
                             "/snapshot_z0.hdf5", "/z0.h5.tmp.123"})
      touch(member + std::string(file));
  touch("combined/z0.h5");
  const std::vector<std::string> files = expand_member_inputs({dir_});
  ASSERT_EQ(files.size(), 6u);
  for (const std::string& file : files) {
    const std::string name = std::filesystem::path(file).filename().string();
    EXPECT_TRUE(name == "z0.h5" || name == "z0.5.h5") << file;
  }
}

TEST_F(FisherInputs, PlainFolderGivesEveryH5File) {
  touch("a.h5");
  touch("b.rsd_x.h5");
  touch("c.txt");
  EXPECT_EQ(expand_member_inputs({dir_}).size(), 2u);
}

}  // namespace
}  // namespace bispec
