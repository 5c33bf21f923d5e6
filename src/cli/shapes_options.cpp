// Option table of `bispec shapes` (docs/conventions.md: Realization suites).
#include "bispec/cli/shapes_options.hpp"

#include <cctype>

#include "option_table.hpp"

namespace bispec {

namespace {

using namespace cli;

const OptionTable<ShapesParams> kShapesOptions = {
    {"input", "FILE.h5", "a `bispec measure` or `bispec combine` output (required)",
     [](ShapesParams& p, const std::string& v) { p.input = v; }},
    {"output", "STEM", "tables go to STEM.equilateral.txt, ... (default: FILE without .h5)",
     [](ShapesParams& p, const std::string& v) { p.output = v; }},
    {"combination", "XYZ",
     "the bispectrum of a measurement of several inputs to tabulate, e.g. AAB (required for one; see "
     "docs/cross-spectra.md)",
     [](ShapesParams& p, const std::string& v) {
       p.combination = v;
       std::transform(p.combination.begin(), p.combination.end(), p.combination.begin(),
                      [](unsigned char c) { return std::toupper(c); });
     }},
    {"generic", "K1,K2", "add a generic set B(k1,k2,theta), h/Mpc (default 0.094,0.141 and 0.14,0.15)",
     [](ShapesParams& p, const std::string& v) { p.generic.push_back(parse_pair(v)); }},
    {"overwrite", nullptr, "replace existing tables",
     [](ShapesParams& p, const std::string& v) { p.overwrite = parse_bool(v); }},
    {"quiet", nullptr, "no log output",
     [](ShapesParams& p, const std::string& v) { p.quiet = parse_bool(v); }},
    {"config", "FILE.ini", "read options from an INI file ([shapes] section) first; flags override it",
     [](ShapesParams& p, const std::string& v) { p.config_file = v; }},
};

}  // namespace

ShapesParams parse_shapes_args(const std::vector<std::string>& args) {
  return parse_options(kShapesOptions, "shapes", args);
}

std::string shapes_options_help() { return options_help(kShapesOptions); }

}  // namespace bispec
