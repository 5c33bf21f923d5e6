// The suite's "plots:" line: the script found from the program, a python chosen by what it can
// import (fake interpreters that succeed or fail on purpose), absolute paths throughout.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "bispec/suite/plot_command.hpp"
#include "temp_dir_test.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;

// Sets an environment variable for one scope and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

class PlotCommandTest : public testing::TempDirTest {
 protected:
  PlotCommandTest() : TempDirTest("bispec_plot_command") {}
  // An executable shell script standing in for python: exits with `status` whatever it is asked.
  std::string fake_python(const std::string& name, int status) const {
    const std::string file = path(name);
    std::ofstream(file) << "#!/bin/sh\nexit " << status << "\n";
    fs::permissions(file, fs::perms::owner_all);
    return file;
  }
};

TEST_F(PlotCommandTest, ScriptComesFromTheSourceTreeOfAnUninstalledBuild) {
  // The test binary sits in build/bin with no ../share/bispec beside it.
  const std::string expected =
      fs::weakly_canonical(fs::path(BISPEC_SOURCE_DIR) / "scripts" / "plot_suite.py").string();
  EXPECT_EQ(plot_script_path(), expected);
}

TEST_F(PlotCommandTest, PythonIsTheFirstThatImportsTheModules) {
  {
    const ScopedEnv python("PYTHON", fake_python("good", 0));
    EXPECT_EQ(plotting_python(), path("good"));
    const std::string command = plot_command("some/results");
    EXPECT_EQ(command, path("good") + " " + plot_script_path() + " " +
                           (fs::current_path() / "some" / "results").string());
  }
  // One that fails, or one that does not exist, is passed over.
  const std::string good = fake_python("good2", 0), bad = fake_python("bad", 1);
  EXPECT_EQ(first_plotting_python({bad, path("missing"), good}), good);
  EXPECT_EQ(first_plotting_python({bad, path("missing")}), "");
}

}  // namespace
}  // namespace bispec
