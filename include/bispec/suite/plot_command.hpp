#pragma once
// The command that draws a suite's figures, written so that it works from wherever the user is.
#include <string>
#include <vector>

namespace bispec {

// Where scripts/plot_suite.py is: beside an installed program (BIN/../share/bispec/), else in the
// source tree this program was built from; empty when neither exists. Absolute.
std::string plot_script_path();

// A python interpreter that finds numpy, h5py and matplotlib: $PYTHON, python3 on PATH, then
// /usr/bin/python3 (Debian's, which the python3-* packages serve), each tried by running it; empty
// when none does. Runs child processes: call it on one rank only.
std::string plotting_python();
// The first of `candidates` (names on PATH or paths) that finds the three modules (importlib's
// find_spec, without importing them), as an absolute path; empty when none does.
std::string first_plotting_python(const std::vector<std::string>& candidates);

// "PYTHON SCRIPT DIR" with absolute paths, or, when a piece is missing, what to install or where to
// find the script. Rank 0 only (it runs plotting_python()).
std::string plot_command(const std::string& results_dir);

}  // namespace bispec
