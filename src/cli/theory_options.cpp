// Option tables of `bispec theory` (docs/conventions.md: Theory).
#include <initializer_list>

#include "bispec/cli/options.hpp"
#include "option_table.hpp"

namespace bispec {

namespace {

using namespace cli;

// `bispec theory` (docs/conventions.md: Theory): options shared by every action, then each action's own, so that an
// option an action does not use is an unknown option there.
const OptionTable<TheoryParams> kTheoryCommonOptions = joined<TheoryParams>({
    {"z", "Z", "redshift (required; with --from the default is the measurement's redshift)",
     [](TheoryParams& p, const std::string& v) { p.z = parse_double(v); }},
    {"power-table", "PK.txt", "linear P(k) at z = 0 (k/h P) instead of --transfer: T and A_phi from it",
     [](TheoryParams& p, const std::string& v) { p.power_table = v; }},
    {"transfer", "eh98|eh98-nowiggle|FILE", "transfer function, or a CAMB transfer file (default eh98)",
     [](TheoryParams& p, const std::string& v) { p.transfer = v; }},
    {"quiet", nullptr, "no progress lines on stderr (the summary and the tables are still written)",
     [](TheoryParams& p, const std::string& v) { p.quiet = parse_bool(v); }},
    {"config", "FILE.ini", "read options from an INI file ([theory] section) first; flags override it",
     [](TheoryParams& p, const std::string& v) { p.config_file = v; }},
}, cosmology_options<TheoryParams>());

const OptionTable<TheoryParams> kTheoryOutputOptions = {
    {"fnl", "F", "fNL of the initial conditions (default 0; bispectrum --from: the file's fnl)",
     [](TheoryParams& p, const std::string& v) { p.fnl = parse_double(v); }},
    {"template", "local|equilateral|orthogonal", "shape of B0, also in P12 (default local)",
     [](TheoryParams& p, const std::string& v) {
       p.primordial = parse_primordial_template(v);
       p.primordial_given = true;
     }},
    {"output", "T.txt|T.h5", "text table, or HDF5 (one dataset per column) if it ends in .h5; required",
     [](TheoryParams& p, const std::string& v) { p.output = v; }},
    {"overwrite", nullptr, "replace an existing output",
     [](TheoryParams& p, const std::string& v) { p.overwrite = parse_bool(v); }},
};

const OptionTable<TheoryParams> kTheoryPowerOptions = {
    {"kmin", "A", "smallest k in h/Mpc; required",
     [](TheoryParams& p, const std::string& v) { p.kmin = parse_double(v); }},
    {"kmax", "B", "largest k in h/Mpc; required",
     [](TheoryParams& p, const std::string& v) { p.kmax = parse_double(v); }},
    {"nk", "N", "number of log-spaced k from kmin to kmax, both included; required",
     [](TheoryParams& p, const std::string& v) { p.nk = parse_int(v); }},
    {"one-loop", nullptr, "add the one-loop columns P22 P13 P12 P_1loop (1e-5 <= k <= 10 h/Mpc)",
     [](TheoryParams& p, const std::string& v) { p.one_loop = parse_bool(v); }},
    {"loop-resolution", "R", "multiply the one-loop quadrature panels by R (default 1; for checks)",
     [](TheoryParams& p, const std::string& v) { p.loop_resolution = parse_int(v); }},
    {"rsd", nullptr, "add Kaiser's redshift-space multipoles P0 P2 P4 P6 of the linear spectrum",
     [](TheoryParams& p, const std::string& v) { p.rsd = parse_bool(v); }},
};

const OptionTable<TheoryParams> kTheoryBispectrumOptions = {
    {"triangles", "TRI.txt", "whitespace table of k1 k2 k3 (h/Mpc)",
     [](TheoryParams& p, const std::string& v) { p.triangles = v; }},
    {"from", "FILE.h5", "evaluate at the effective triangles of a `bispec measure` or `combine` file",
     [](TheoryParams& p, const std::string& v) { p.from = v; }},
    {"bin-average", nullptr,
     "with --from: add B0_bin B112_bin B_tree_bin, averaged over each bin's fundamental triangles",
     [](TheoryParams& p, const std::string& v) { p.bin_average = parse_bool(v); }},
    {"one-loop", nullptr, "add the one-loop columns B222 ... B113II B_1loop Q_tree Q_1loop (local template)",
     [](TheoryParams& p, const std::string& v) { p.one_loop = parse_bool(v); }},
    {"kir", "K",
     "infrared cutoff of B112II in h/Mpc (default with --from: 2 pi / box_size; unused at fNL = 0)",
     [](TheoryParams& p, const std::string& v) { p.kir = parse_double(v); }},
    {"loop-resolution", "R", "multiply the one-loop quadrature panels by R (default 1; for checks)",
     [](TheoryParams& p, const std::string& v) { p.loop_resolution = parse_int(v); }},
    {"rsd", nullptr,
     "add the tree-level redshift-space multipoles B0_1 B2_1 ... B6_3 (L_ell on leg j)",
     [](TheoryParams& p, const std::string& v) { p.rsd = parse_bool(v); }},
};

const OptionTable<TheoryParams>& theory_options(TheoryAction action) {
  const auto join = [](std::initializer_list<const OptionTable<TheoryParams>*> parts) {
    OptionTable<TheoryParams> table;
    for (const auto* part : parts) table.insert(table.end(), part->begin(), part->end());
    return table;
  };
  static const OptionTable<TheoryParams> summary = kTheoryCommonOptions;
  static const OptionTable<TheoryParams> power =
      join({&kTheoryPowerOptions, &kTheoryCommonOptions, &kTheoryOutputOptions});
  static const OptionTable<TheoryParams> bispectrum =
      join({&kTheoryBispectrumOptions, &kTheoryCommonOptions, &kTheoryOutputOptions});
  switch (action) {
    case TheoryAction::power:
      return power;
    case TheoryAction::bispectrum:
      return bispectrum;
    case TheoryAction::summary:
      break;
  }
  return summary;
}

}  // namespace

TheoryParams parse_theory_args(const std::vector<std::string>& args) {
  if (args.empty() || starts_with(args.front(), "--"))
    throw Error("theory", "missing action: summary, power or bispectrum (see bispec theory --help)");
  const TheoryAction action = parse_theory_action(args.front());
  TheoryParams params =
      parse_options(theory_options(action), "theory", std::vector<std::string>(args.begin() + 1, args.end()));
  params.action = action;
  return params;
}

std::string theory_options_help(TheoryAction action) { return options_help(theory_options(action)); }

}  // namespace bispec
