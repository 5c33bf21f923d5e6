#include "bispec/cli/options.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "bispec/core/error.hpp"
#include "bispec/estimate/multipole_orders.hpp"
#include "option_table.hpp"

namespace bispec {

namespace {

using namespace cli;

// Comma-separated combination letters: "AAB,ABB", upper-cased.
std::vector<std::string> parse_combinations(const std::string& text) {
  std::vector<std::string> combos = split_commas(text);
  for (std::string& item : combos)
    std::transform(item.begin(), item.end(), item.begin(), [](unsigned char c) { return std::toupper(c); });
  return combos;
}

// The options of input W (2 or 3): --inputW, --formatW, ... (docs/conventions.md: Command line).
template <int W>
OptionTable<MeasureParams> more_input_options() {
  constexpr std::size_t k = W - 2;
  static const std::string n = std::to_string(W);
  static const std::string names[] = {"input" + n, "format" + n,     "dataset" + n, "mesh-kind" + n,
                                      "mas" + n,   "interlace" + n, "shot-noise" + n, "ptype" + n,
                                      "catalog" + n, "weight" + n,   "mass-min" + n,   "mass-max" + n,
                                      "columns" + n};
  static const std::string letter = W == 2 ? "B" : "C";
  static const std::string input_help = W == 2 ? "a second input (B): cross-spectra with --input (A)"
                                               : "a third input (C), with --input2";
  const auto help = [](const char* what) {
    return std::string(what) + " of input " + letter + " (default: the option without the number)";
  };
  static const std::string helps[] = {help("format"),          help("mesh dataset"), help("mesh kind"),
                                      help("mass assignment"), help("interlacing") + "; =false: off",
                                      help("shot noise"),      help("Gadget particle types"),
                                      help("group catalogue objects"), help("object weights"),
                                      help("lower mass cut"),  help("upper mass cut"),
                                      help("HDF5 catalogue datasets")};
  return {
      {names[0].c_str(), "PATH", input_help.c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].input = v; }},
      {names[1].c_str(), "FORMAT", helps[0].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].format = parse_input_format(v); }},
      {names[2].c_str(), "NAME", helps[1].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].dataset = v; }},
      {names[3].c_str(), "delta|density", helps[2].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].mesh_kind = parse_mesh_kind(v); }},
      {names[4].c_str(), "ngp|cic|tsc|pcs", helps[3].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].mas = parse_mass_assignment(v); }},
      {names[5].c_str(), nullptr, helps[4].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].interlace = parse_bool(v); }},
      {names[6].c_str(), "auto|poisson|none", helps[5].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].shot_noise = parse_shot_noise_mode(v); }},
      {names[7].c_str(), "LIST", helps[6].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].ptypes = parse_ptypes(v); }},
      {names[8].c_str(), "group|subhalo", helps[7].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].catalog = parse_catalog_kind(v); }},
      {names[9].c_str(), "auto|none|mass", helps[8].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].weight = parse_weight_choice(v); }},
      {names[10].c_str(), "M", helps[9].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].mass_min = parse_double(v); }},
      {names[11].c_str(), "M", helps[10].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].mass_max = parse_double(v); }},
      {names[12].c_str(), "KEY=NAME,...", helps[11].c_str(),
       [](MeasureParams& p, const std::string& v) { p.more_inputs[k].columns = parse_catalog_columns(v); }},
  };
}

// The orders --multipoles takes, from their one list (estimate/multipole_orders.hpp).
const std::string kMultipolesHelp = "also P_ell and B_ell with L_ell(mu) on each sorted leg, e.g. 0,2,4 (of " +
                                    multipole_orders_text() +
                                    "); with several inputs of every cross power and combination";

// The order is the order of `bispec measure --help`.
const OptionTable<MeasureParams> kMeasureOptions = joined(
    joined(
        OptionTable<MeasureParams>{
            {"input", "PATH", "snapshot (a piece or the stem of a multi-file one) or mesh; required",
             [](MeasureParams& p, const std::string& v) { p.input = v; }},
            {"format", "auto|gadget-hdf5|gadget|mesh-hdf5|gadget-groups|hdf5-columns|text|npy",
             "input format (default auto: detected from the file; docs/inputs.md)",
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
            {"override-header", nullptr,
             "use --box and --length-unit even where they contradict the input's header, and wrap positions "
             "outside "
             "the box they give (both are errors otherwise)",
             [](MeasureParams& p, const std::string& v) { p.override_header = parse_bool(v); }},
            {"shot-noise", "auto|poisson|none", "shot noise (default auto: none for a mesh or a lattice)",
             [](MeasureParams& p, const std::string& v) { p.shot_noise = parse_shot_noise_mode(v); }},
            {"ptype", "LIST", "Gadget particle types read: comma list or all (default 1)",
             [](MeasureParams& p, const std::string& v) { p.ptypes = parse_ptypes(v); }},
            {"catalog", "group|subhalo",
             "objects of a Gadget-4 group catalogue: FOF groups or SUBFIND subhalos (default group)",
             [](MeasureParams& p, const std::string& v) { p.catalog = parse_catalog_kind(v); }},
            {"weight", "auto|none|mass",
             "object weights (default auto: snapshot masses, a table's weight column, 1 for groups)",
             [](MeasureParams& p, const std::string& v) { p.weight = parse_weight_choice(v); }},
            {"mass-min", "M", "keep group catalogue objects with mass >= M in M_sun/h (default 0)",
             [](MeasureParams& p, const std::string& v) { p.mass_min = parse_double(v); }},
            {"mass-max", "M", "keep group catalogue objects with mass < M in M_sun/h (default 0: no limit)",
             [](MeasureParams& p, const std::string& v) { p.mass_max = parse_double(v); }},
            {"columns", "KEY=NAME,...",
             "datasets of an HDF5 catalogue: position=NAME (required), weight=, velocity=",
             [](MeasureParams& p, const std::string& v) { p.columns = parse_catalog_columns(v); }},
            {"fnl", "F", "fNL label of the output (overrides the header)",
             [](MeasureParams& p, const std::string& v) { p.fnl = parse_double(v); }},
            {"seed", "S", "seed label of the output (overrides the header)",
             [](MeasureParams& p, const std::string& v) { p.seed = parse_long(v); }},
            {"template", "local|equilateral|orthogonal",
             "template label of the fNL (overrides the header's fnl_template; absent there: local)",
             [](MeasureParams& p, const std::string& v) { p.fnl_template = parse_primordial_template(v); }},
            {"fields-made-by", "TEXT",
             "what made the particles, e.g. 'Gadget-4 N-body' (a label for plots and tables; overrides the "
             "input's)",
             [](MeasureParams& p, const std::string& v) { p.fields_made_by = v; }},
            {"output", "OUT.h5", "HDF5 result file, in an existing folder; required",
             [](MeasureParams& p, const std::string& v) { p.output = v; }},
            {"text", "OUT.txt",
             "also write the rows as text tables: OUT.txt (triangles), OUT.power.txt (power)",
             [](MeasureParams& p, const std::string& v) { p.text = v; }},
            {"shapes", nullptr,
             "also write the shape-set tables OUT.equilateral.txt, OUT.isosceles.txt, OUT.squeezed.txt, "
             "OUT.generic1.txt, OUT.generic2.txt beside OUT.h5",
             [](MeasureParams& p, const std::string& v) { p.shapes = parse_bool(v); }},
            {"overwrite", nullptr, "replace existing output files",
             [](MeasureParams& p, const std::string& v) { p.overwrite = parse_bool(v); }},
            {"quiet", nullptr, "no log output",
             [](MeasureParams& p, const std::string& v) { p.quiet = parse_bool(v); }},
            {"precision", "single|double", "floating type of the shell fields (default single)",
             [](MeasureParams& p, const std::string& v) { p.precision = parse_precision(v); }},
            {"shell-grid", "auto|full",
             "grid of the shell fields and triangle sums: auto, the smallest exact one for kmax (default); "
             "full, the mesh",
             [](MeasureParams& p, const std::string& v) { p.shell_grid = parse_shell_grid(v); }},
            {"threads", "T", "threads per rank (default 0: the cores the rank may use)",
             [](MeasureParams& p, const std::string& v) { p.threads = parse_int(v); }},
            {"cache-dir", "DIR",
             "cache of triangle counts and FFTW plans, created with its parents if missing (default:"
             " $BISPEC_CACHE_DIR, $XDG_CACHE_HOME/bispec or ~/.cache/bispec; none: off)",
             [](MeasureParams& p, const std::string& v) { p.cache_dir = v; }},
            {"memory-budget", "GB", "memory per rank in GB (default 0: no limit)",
             [](MeasureParams& p, const std::string& v) { p.memory_budget_gb = parse_double(v); }},
            {"chunk-particles", "N",
             "particles per rank read, distributed and assigned at once from a Gadget snapshot (default 0: as"
             " many as --memory-budget leaves room for, at most 16777216)",
             [](MeasureParams& p, const std::string& v) { p.chunk_particles = parse_long(v); }},
            {"config", "FILE.ini", "read options from an INI file first; flags override it",
             [](MeasureParams& p, const std::string& v) { p.config_file = v; }},
            {"combinations", "LIST", "bispectra of several inputs, e.g. AAB,ABB (default: every one)",
             [](MeasureParams& p, const std::string& v) { p.combinations = parse_combinations(v); }},
            {"rsd-axis", "x|y|z|all",
             "move the particles along this axis by v/(aH) before assignment (redshift space; needs "
             "velocities); "
             "all: along x, y and z in turn, the mean and each axis's tables written",
             [](MeasureParams& p, const std::string& v) {
               const int axis = parse_rsd_axis(v);
               p.rsd_all_axes = axis == kEveryAxis;
               p.rsd_axis.reset();
               if (!p.rsd_all_axes) p.rsd_axis = axis;
             }},
            {"los", "x|y|z", "line of sight of the multipoles (default: --rsd-axis if given, else z)",
             [](MeasureParams& p, const std::string& v) { p.los = parse_axis(v); }},
            {"multipoles", "LIST", kMultipolesHelp.c_str(),
             [](MeasureParams& p, const std::string& v) {
               p.multipoles.clear();
               for (const std::string& item : split_commas(v)) p.multipoles.push_back(parse_int(item));
             }},
            {"no-bispectrum", nullptr,
             "the power spectra alone (P, P_ell, every cross P): no triangle counts, shell fields or "
             "triangle cache; the file has only the power groups",
             [](MeasureParams& p, const std::string& v) { p.bispectrum = !parse_bool(v); }},
        },
        more_input_options<2>()),
    more_input_options<3>());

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

}  // namespace bispec