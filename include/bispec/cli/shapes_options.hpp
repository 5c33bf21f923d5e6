#pragma once
// Command line of `bispec shapes` (docs/conventions.md: Realization suites), from the shared option table.
#include <string>
#include <vector>

#include "bispec/combine/run_shapes.hpp"

namespace bispec {

// `bispec shapes --input FILE.h5 [--output STEM] [--generic K1,K2]... [--overwrite] [--quiet]
// [--config FILE.ini]`: INI section [shapes]; files and ranges are left to ShapesParams::validate().
ShapesParams parse_shapes_args(const std::vector<std::string>& args);
std::string shapes_options_help();

}  // namespace bispec
