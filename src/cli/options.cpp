#include "bispec/cli/options.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {

// Value parsers throw Error(what) without a where; apply_option() adds the flag or FILE:LINE.

std::string trim(const std::string& text) {
  const auto is_space = [](unsigned char c) { return std::isspace(c) != 0; };
  const auto first = std::find_if_not(text.begin(), text.end(), is_space);
  const auto last = std::find_if_not(text.rbegin(), text.rend(), is_space).base();
  return first < last ? std::string(first, last) : std::string();
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// from_chars does not take a leading '+'; people write "+100" for fNL.
const char* skip_plus(const std::string& text) {
  const char* first = text.data();
  if (text.size() > 1 && text[0] == '+' &&
      (std::isdigit(static_cast<unsigned char>(text[1])) || text[1] == '.'))
    ++first;
  return first;
}

long long parse_long(const std::string& text) {
  const char* last = text.data() + text.size();
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(skip_plus(text), last, value);
  if (ec == std::errc::result_out_of_range) throw Error("'" + text + "' is out of range");
  if (text.empty() || ec != std::errc() || ptr != last) throw Error("'" + text + "' is not an integer");
  return value;
}

int parse_int(const std::string& text) {
  const long long value = parse_long(text);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    throw Error("'" + text + "' is out of range");
  return static_cast<int>(value);
}

double parse_double(const std::string& text) {
  const char* last = text.data() + text.size();
  double value = 0;
  const auto [ptr, ec] = std::from_chars(skip_plus(text), last, value);
  if (ec == std::errc::result_out_of_range) throw Error("'" + text + "' is out of range");
  if (text.empty() || ec != std::errc() || ptr != last) throw Error("'" + text + "' is not a number");
  if (!std::isfinite(value)) throw Error("'" + text + "' is not a finite number");
  return value;
}

std::vector<int> parse_ptypes(const std::string& text) {
  if (text == "all") return {0, 1, 2, 3, 4, 5};
  std::vector<int> types;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty()) throw Error("empty entry in particle type list '" + text + "'");
    const int type = parse_int(item);
    if (std::find(types.begin(), types.end(), type) != types.end())
      throw Error("particle type " + item + " is listed twice in '" + text + "'");
    types.push_back(type);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::sort(types.begin(), types.end());
  return types;
}

// One option of a subcommand whose settings live in a struct P. A table of these drives the flag and
// the INI parser and the --help text alike, so they cannot disagree.
template <class P>
struct OptionSpec {
  const char* name;     // long flag without "--", also the INI key
  const char* metavar;  // nullptr: a switch, true when given without "=value"
  const char* help;
  void (*apply)(P&, const std::string& value);
};
template <class P>
using OptionTable = std::vector<OptionSpec<P>>;

// The order is the order of `bispec measure --help`.
const OptionTable<MeasureParams> kMeasureOptions = {
    {"input", "PATH", "snapshot (a piece or the stem of a multi-file one) or mesh; required",
     [](MeasureParams& p, const std::string& v) { p.input = v; }},
    {"format", "auto|gadget-hdf5|gadget|mesh-hdf5", "input format (default auto: detected from the file)",
     [](MeasureParams& p, const std::string& v) { p.format = parse_input_format(v); }},
    {"dataset", "NAME", "mesh dataset (default: the file's only 3-D dataset)",
     [](MeasureParams& p, const std::string& v) { p.dataset = v; }},
    {"mesh-kind", "delta|density", "the mesh holds delta or rho (default delta)",
     [](MeasureParams& p, const std::string& v) { p.mesh_kind = parse_mesh_kind(v); }},
    {"ngrid", "N", "FFT cells per side, even; required for particles",
     [](MeasureParams& p, const std::string& v) { p.ngrid = parse_int(v); }},
    {"box", "L", "box side in Mpc/h (default: from the file)",
     [](MeasureParams& p, const std::string& v) { p.box = parse_double(v); }},
    {"mas", "ngp|cic|tsc|pcs", "mass assignment scheme (default cic)",
     [](MeasureParams& p, const std::string& v) { p.mas = parse_mass_assignment(v); }},
    {"interlace", nullptr, "interlaced second assignment (Sefusatti et al. 2016)",
     [](MeasureParams& p, const std::string& v) { p.interlace = parse_bool(v); }},
    {"deconvolve", nullptr, "divide by the window (default: on for particles, off for a mesh)",
     [](MeasureParams& p, const std::string& v) {
       if (v == "auto")
         p.deconvolve.reset();
       else
         p.deconvolve = parse_bool(v);
     }},
    {"no-deconvolve", nullptr, "do not divide by the assignment window",
     [](MeasureParams& p, const std::string& v) { p.deconvolve = !parse_bool(v); }},
    {"dk", "X", "bin width in units of k_f (default 3)",
     [](MeasureParams& p, const std::string& v) { p.dk = parse_double(v); }},
    {"kmin", "K", "lower edge of the first bin in h/Mpc (default dk k_f / 2)",
     [](MeasureParams& p, const std::string& v) { p.kmin = parse_double(v); }},
    {"kmax", "K", "largest bispectrum k in h/Mpc (default: largest edge <= N k_f / 3)",
     [](MeasureParams& p, const std::string& v) { p.kmax = parse_double(v); }},
    {"open-triangles", nullptr, "also bin triples whose bin centres do not close",
     [](MeasureParams& p, const std::string& v) { p.open_triangles = parse_bool(v); }},
    {"allow-aliasing", nullptr, "allow --kmax above N k_f / 3 (aliased triangles)",
     [](MeasureParams& p, const std::string& v) { p.allow_aliasing = parse_bool(v); }},
    {"length-unit", "auto|mpc|kpc", "length unit of the input (default auto: from the header)",
     [](MeasureParams& p, const std::string& v) { p.length_unit = parse_length_unit(v); }},
    {"shot-noise", "auto|poisson|none", "shot noise (default auto: none for a mesh or a lattice)",
     [](MeasureParams& p, const std::string& v) { p.shot_noise = parse_shot_noise_mode(v); }},
    {"ptype", "LIST", "Gadget particle types read: comma list or all (default 1)",
     [](MeasureParams& p, const std::string& v) { p.ptypes = parse_ptypes(v); }},
    {"fnl", "F", "fNL label of the output (overrides the header)",
     [](MeasureParams& p, const std::string& v) { p.fnl = parse_double(v); }},
    {"seed", "S", "seed label of the output (overrides the header)",
     [](MeasureParams& p, const std::string& v) { p.seed = parse_long(v); }},
    {"output", "OUT.h5", "HDF5 result file; required",
     [](MeasureParams& p, const std::string& v) { p.output = v; }},
    {"text", "OUT.txt", "also write the triangle rows as a text table",
     [](MeasureParams& p, const std::string& v) { p.text = v; }},
    {"overwrite", nullptr, "replace existing output files",
     [](MeasureParams& p, const std::string& v) { p.overwrite = parse_bool(v); }},
    {"quiet", nullptr, "no log output",
     [](MeasureParams& p, const std::string& v) { p.quiet = parse_bool(v); }},
    {"precision", "single|double", "floating type of the shell fields (default single)",
     [](MeasureParams& p, const std::string& v) { p.precision = parse_precision(v); }},
    {"threads", "T", "threads per rank (default 0: the cores the rank may use)",
     [](MeasureParams& p, const std::string& v) { p.threads = parse_int(v); }},
    {"cache-dir", "DIR",
     "cache of triangle counts (default: $BISPEC_CACHE_DIR, $XDG_CACHE_HOME/bispec or ~/.cache/bispec;"
     " none: off)",
     [](MeasureParams& p, const std::string& v) { p.cache_dir = v; }},
    {"memory-budget", "GB", "memory per rank in GB (default 0: no limit)",
     [](MeasureParams& p, const std::string& v) { p.memory_budget_gb = parse_double(v); }},
    {"config", "FILE.ini", "read options from an INI file first; flags override it",
     [](MeasureParams& p, const std::string& v) { p.config_file = v; }},
};

const OptionTable<ExampleParams> kExampleOptions = {
    {"output", "STEM", "write STEM.hdf5; required",
     [](ExampleParams& p, const std::string& v) { p.stem = v; }},
    {"particles", "NP", "particles per side (default 64)",
     [](ExampleParams& p, const std::string& v) { p.snapshot.particles_per_side = parse_int(v); }},
    {"box", "L", "box side in Mpc/h (default 1000)",
     [](ExampleParams& p, const std::string& v) { p.snapshot.box = parse_double(v); }},
    {"seed", "S", "seed of the Gaussian field (default 1)",
     [](ExampleParams& p, const std::string& v) {
       const long long seed = parse_long(v);
       if (seed < 0) throw Error("'" + v + "' is negative");
       p.snapshot.seed = static_cast<std::uint64_t>(seed);
     }},
    {"overwrite", nullptr, "replace an existing STEM.hdf5",
     [](ExampleParams& p, const std::string& v) { p.overwrite = parse_bool(v); }},
    {"quiet", nullptr, "do not print the files written",
     [](ExampleParams& p, const std::string& v) { p.quiet = parse_bool(v); }},
};

// `bispec theory` (SPEC §11): options shared by every action, then each action's own, so that an
// option an action does not use is an unknown option there.
const OptionTable<TheoryParams> kTheoryCommonOptions = {
    {"z", "Z", "redshift (required; with --from the default is the measurement's redshift)",
     [](TheoryParams& p, const std::string& v) { p.z = parse_double(v); }},
    {"transfer", "eh98|eh98-nowiggle|FILE", "transfer function, or a CAMB transfer file (default eh98)",
     [](TheoryParams& p, const std::string& v) { p.transfer = v; }},
    {"h", "H", "H0 / (100 km/s/Mpc) (default 0.7)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.h = parse_double(v); }},
    {"omega-m", "OM", "matter density today, flat LCDM (default 0.279)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.omega_m = parse_double(v); }},
    {"omega-b", "OB", "baryon density today (default 0.0462)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.omega_b = parse_double(v); }},
    {"ns", "NS", "primordial spectral index (default 0.96)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.ns = parse_double(v); }},
    {"A-phi", "A", "Delta^2_phi at k0 = 0.02/Mpc (default 7.96e-10)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.A_phi = parse_double(v); }},
    {"sigma8", "S8", "normalise to this sigma8(z=0) instead of --A-phi",
     [](TheoryParams& p, const std::string& v) { p.cosmology.sigma8 = parse_double(v); }},
    {"T-cmb", "K", "CMB temperature for EH98 (default 2.7255)",
     [](TheoryParams& p, const std::string& v) { p.cosmology.T_cmb = parse_double(v); }},
    {"config", "FILE.ini", "read options from an INI file ([theory] section) first; flags override it",
     [](TheoryParams& p, const std::string& v) { p.config_file = v; }},
};

const OptionTable<TheoryParams> kTheoryOutputOptions = {
    {"fnl", "F", "local fNL of the initial conditions (default 0)",
     [](TheoryParams& p, const std::string& v) { p.fnl = parse_double(v); }},
    {"one-loop", nullptr, "one-loop terms (not implemented yet: an error)",
     [](TheoryParams& p, const std::string& v) { p.one_loop = parse_bool(v); }},
    {"output", "T.txt", "text table; required", [](TheoryParams& p, const std::string& v) { p.output = v; }},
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
};

const OptionTable<TheoryParams> kTheoryBispectrumOptions = {
    {"triangles", "TRI.txt", "whitespace table of k1 k2 k3 (h/Mpc)",
     [](TheoryParams& p, const std::string& v) { p.triangles = v; }},
    {"from", "MEAS.h5", "evaluate at the effective triangles of a `bispec measure` file",
     [](TheoryParams& p, const std::string& v) { p.from = v; }},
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

template <class P>
bool is_config(const OptionSpec<P>& spec) {
  return std::strcmp(spec.name, "config") == 0;
}

template <class P>
const OptionSpec<P>* find_option(const OptionTable<P>& table, const std::string& name) {
  for (const auto& spec : table)
    if (name == spec.name) return &spec;
  return nullptr;
}

// Optimal-string-alignment distance: a swapped pair of letters ("ngird") counts as one edit.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// "; did you mean --ngrid?" for a near miss, "" otherwise.
template <class P>
std::string suggestion(const OptionTable<P>& table, const std::string& prefix, const std::string& name) {
  const OptionSpec<P>* best = nullptr;
  std::size_t best_distance = name.size() >= 5 ? 3 : 2;
  for (const auto& spec : table) {
    const std::size_t distance = edit_distance(name, spec.name);
    if (distance < best_distance) best = &spec, best_distance = distance;
  }
  return best ? "; did you mean " + prefix + best->name + "?" : "";
}

template <class P>
void apply_option(const OptionSpec<P>& spec, P& params, const std::string& value, const std::string& where,
                  const std::string& prefix) {
  try {
    spec.apply(params, value);
  } catch (const Error& e) {
    throw Error(where, prefix + e.what());
  }
}

// Entries outside any section or in [`subcommand`] are read; any other section is an error.
template <class P>
void apply_config_file(const OptionTable<P>& table, const std::string& subcommand, const std::string& path,
                       P& params) {
  std::map<std::string, int> line_of_key;
  for (const IniEntry& entry : read_ini_file(path)) {
    const std::string where = path + ":" + std::to_string(entry.line);
    if (!entry.section.empty() && entry.section != subcommand)
      throw Error(where, "section [" + entry.section + "] is not read by `bispec " + subcommand + "` (use [" +
                             subcommand + "])");
    const OptionSpec<P>* spec = find_option(table, entry.key);
    if (!spec) throw Error(where, "unknown key '" + entry.key + "'" + suggestion(table, "", entry.key));
    if (is_config(*spec)) throw Error(where, "'config' cannot be set inside a config file");
    const auto [previous, inserted] = line_of_key.emplace(entry.key, entry.line);
    if (!inserted)
      throw Error(where, "'" + entry.key + "' is already set on line " + std::to_string(previous->second));
    if (entry.value.empty()) throw Error(where, "missing value for '" + entry.key + "'");
    apply_option(*spec, params, entry.value, where, entry.key + ": ");
  }
}

// Flags of `bispec SUBCOMMAND`; a --config file (if the table has that option) is applied first.
template <class P>
P parse_options(const OptionTable<P>& table, const std::string& subcommand,
                const std::vector<std::string>& args) {
  struct GivenFlag {
    const OptionSpec<P>* spec;
    std::string flag;
    std::string value;
  };
  const std::string see_help = " (see bispec " + subcommand + " --help)";
  std::vector<GivenFlag> given;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& token = args[i];
    if (token.size() <= 2 || !starts_with(token, "--"))
      throw Error(token, "unexpected argument; options start with \"--\"" + see_help);
    const auto equals = token.find('=');
    const std::string name = token.substr(2, equals == std::string::npos ? std::string::npos : equals - 2);
    const std::string flag = "--" + name;
    const OptionSpec<P>* spec = find_option(table, name);
    if (!spec) throw Error(flag, "unknown option" + suggestion(table, "--", name) + see_help);
    std::string value;
    if (equals != std::string::npos) {
      value = token.substr(equals + 1);
      if (value.empty()) throw Error(flag, "missing value after '='");
    } else if (spec->metavar == nullptr) {
      value = "true";
    } else {
      // "--input --ngrid 64" is a forgotten value, not an input file named "--ngrid".
      if (i + 1 == args.size() || starts_with(args[i + 1], "--"))
        throw Error(flag, std::string("needs a value (") + spec->metavar + ")");
      value = args[++i];
    }
    given.push_back({spec, flag, value});
  }

  P params;
  const auto config_count =
      std::count_if(given.begin(), given.end(), [](const GivenFlag& g) { return is_config(*g.spec); });
  if (config_count > 1) throw Error("--config", "given more than once");
  for (const GivenFlag& g : given)
    if (is_config(*g.spec)) {
      apply_option(*g.spec, params, g.value, g.flag, "");
      apply_config_file(table, subcommand, g.value, params);
    }
  for (const GivenFlag& g : given)
    if (!is_config(*g.spec)) apply_option(*g.spec, params, g.value, g.flag, "");
  return params;
}

template <class P>
std::string options_help(const OptionTable<P>& table) {
  std::string help;
  for (const auto& spec : table) {
    std::string left =
        std::string("  --") + spec.name + (spec.metavar ? std::string(" ") + spec.metavar : "");
    constexpr std::size_t column = 32;
    left += left.size() < column ? std::string(column - left.size(), ' ') : "\n" + std::string(column, ' ');
    help += left + spec.help + "\n";
  }
  return help;
}

// The value part of `key = value`: a quoted string, or the text before a comment that follows
// whitespace (so that a path like "run#3" keeps its '#').
std::string ini_value(const std::string& raw, const std::string& where) {
  const std::string text = trim(raw);
  const auto is_comment = [](const std::string& rest) {
    return rest.empty() || rest[0] == '#' || rest[0] == ';';
  };
  if (!text.empty() && text[0] == '"') {
    const auto close = text.find('"', 1);
    if (close == std::string::npos) throw Error(where, "unterminated quote in '" + text + "'");
    if (!is_comment(trim(text.substr(close + 1))))
      throw Error(where, "unexpected text after the quoted value");
    return text.substr(1, close - 1);
  }
  for (std::size_t i = 0; i < text.size(); ++i)
    if ((text[i] == '#' || text[i] == ';') &&
        (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1]))))
      return trim(text.substr(0, i));
  return text;
}

}  // namespace

std::vector<IniEntry> read_ini_file(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path, "is a directory, not a config file");
  std::ifstream in(path);
  if (!in) throw Error(path, std::string("cannot read config file: ") + std::strerror(errno));
  std::vector<IniEntry> entries;
  std::string line, section;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // files written on Windows
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#' || text[0] == ';') continue;
    const std::string where = path + ":" + std::to_string(number);
    if (text[0] == '[') {
      if (text.back() != ']') throw Error(where, "unterminated section header '" + text + "'");
      section = trim(text.substr(1, text.size() - 2));
      if (section.empty()) throw Error(where, "empty section name");
      continue;
    }
    const auto equals = text.find('=');
    if (equals == std::string::npos) throw Error(where, "expected 'key = value', got '" + text + "'");
    const std::string key = trim(text.substr(0, equals));
    if (key.empty()) throw Error(where, "missing key before '='");
    entries.push_back({section, key, ini_value(text.substr(equals + 1), where), number});
  }
  if (in.bad()) throw Error(path, std::string("cannot read config file: ") + std::strerror(errno));
  return entries;
}

MeasureParams parse_measure_args(const std::vector<std::string>& args) {
  return parse_options(kMeasureOptions, "measure", args);
}

std::string measure_options_help() { return options_help(kMeasureOptions); }

ExampleParams parse_example_args(const std::vector<std::string>& args) {
  return parse_options(kExampleOptions, "example", args);
}

std::string example_options_help() { return options_help(kExampleOptions); }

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
