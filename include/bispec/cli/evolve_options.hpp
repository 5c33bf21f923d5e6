#pragma once
// `bispec evolve` options (docs/conventions.md: Evolution): flags and an INI file ([evolve] section)
// through the shared option table, with the same rules as `bispec measure` (see cli/options.hpp).
#include <string>
#include <vector>

#include "bispec/evolve/evolve_params.hpp"

namespace bispec {

EvolveParams parse_evolve_args(const std::vector<std::string>& args);
std::string evolve_options_help();

}  // namespace bispec
