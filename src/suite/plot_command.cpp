// How to draw a suite's figures from wherever the user is: the absolute path of plot_suite.py and a
// python that has its modules (the choice scripts/run-example.sh makes).
#include "bispec/suite/plot_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

extern char** environ;  // POSIX: the process environment, handed to the child unchanged

namespace bispec {

namespace fs = std::filesystem;

namespace {

// True when `python` finds numpy, h5py and matplotlib. posix_spawn rather than fork, so an
// MPI library with fork handlers is not involved.
bool finds_plot_modules(const std::string& python) {
  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return false;
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  // find_spec locates the modules without importing them (matplotlib's import takes a second).
  std::vector<std::string> args = {
      python, "-c",
      "import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in "
      "('numpy', 'h5py', 'matplotlib')))"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// A name on PATH as an absolute path, so that the printed command does not depend on PATH.
std::string on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return fs::absolute(name).string();
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
    std::error_code ec;
    if (!candidate.parent_path().empty() && fs::is_regular_file(candidate, ec)) return candidate.string();
    start = end + 1;
  }
  return name;
}

}  // namespace

std::string plot_script_path() {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "bispec" / "plot_suite.py");
#ifdef BISPEC_SOURCE_DIR
  candidates.push_back(fs::path(BISPEC_SOURCE_DIR) / "scripts" / "plot_suite.py");
#endif
  for (const fs::path& candidate : candidates)
    if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate, ec).string();
  return "";
}

std::string first_plotting_python(const std::vector<std::string>& candidates) {
  for (const std::string& candidate : candidates)
    if (finds_plot_modules(candidate)) return on_path(candidate);
  return "";
}

std::string plotting_python() {
  std::vector<std::string> candidates;
  if (const char* python = std::getenv("PYTHON"); python && *python) candidates.emplace_back(python);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  return first_plotting_python(candidates);
}

std::string plot_command(const std::string& results_dir) {
  std::error_code ec;
  const std::string dir = fs::absolute(results_dir, ec).lexically_normal().string();
  const std::string script = plot_script_path();
  if (script.empty())
    return "plot_suite.py not found beside this program (share/bispec) nor in its source tree; it is "
           "scripts/plot_suite.py of the bispec sources: python3 scripts/plot_suite.py " +
           dir;
  const std::string python = plotting_python();
  if (python.empty())
    return "no python3 here has numpy, h5py and matplotlib: install them (Debian: apt-get install "
           "python3-numpy python3-h5py python3-matplotlib; or pip install numpy h5py matplotlib), then "
           "python3 " +
           script + " " + dir;
  return python + " " + script + " " + dir;
}

}  // namespace bispec
