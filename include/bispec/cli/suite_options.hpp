#pragma once
// `bispec suite` options: flags and an INI file ([suite] section) through the shared option table,
// with the same rules as `bispec measure` (see cli/options.hpp).
#include <string>
#include <vector>

#include "bispec/suite/suite_params.hpp"

namespace bispec {

SuiteParams parse_suite_args(const std::vector<std::string>& args);
std::string suite_options_help();

}  // namespace bispec
