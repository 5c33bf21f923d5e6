#pragma once
// `bispec ics` options (docs/conventions.md: Initial conditions): flags and an INI file ([ics] section) through the shared option
// table, with the same rules as `bispec measure` (see cli/options.hpp).
#include <string>
#include <vector>

#include "bispec/ics/ics_params.hpp"

namespace bispec {

IcsParams parse_ics_args(const std::vector<std::string>& args);
std::string ics_options_help();

}  // namespace bispec
