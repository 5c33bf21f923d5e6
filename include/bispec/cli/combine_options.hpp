#pragma once
// Command line of `bispec combine` (docs/conventions.md: Realization suites): options from the shared option table, member files as
// positional arguments.
#include <string>
#include <vector>

#include "bispec/combine/run_combine.hpp"

namespace bispec {

// `bispec combine --output OUT.h5 [--overwrite] [--quiet] [--tables yes|no] [--generic K1,K2]...
// [--config FILE.ini] FILE...`: arguments not starting with "--" (and all after a lone "--") are the
// member files. Each --generic adds one pair (INI: one `generic = K1,K2` line). Same flag and INI
// rules as measure, INI section [combine]; ranges and files are left to CombineParams::validate().
CombineParams parse_combine_args(const std::vector<std::string>& args);
std::string combine_options_help();

}  // namespace bispec
