#pragma once
// Command line of `bispec fisher` (docs/fisher.md): options from the shared option table, member
// files or suite folders as positional arguments.
#include <string>
#include <vector>

#include "bispec/fisher/run_fisher.hpp"

namespace bispec {

// `bispec fisher --output OUT [--covariance gaussian|sample|shrinkage] [--kmax K] [--overwrite]
// [--quiet] [--config FILE.ini] MEMBER...|DIR...`: arguments not starting with "--" (and all after a
// lone "--") are the inputs. Same flag and INI rules as measure, INI section [fisher].
FisherParams parse_fisher_args(const std::vector<std::string>& args);
std::string fisher_options_help();

}  // namespace bispec
