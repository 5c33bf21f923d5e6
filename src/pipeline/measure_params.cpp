#include "bispec/pipeline/measure_params.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <system_error>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/core/named_choice.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/estimate/multipole_orders.hpp"
#include "bispec/output/measurement_writer.hpp"

namespace bispec {

namespace fs = std::filesystem;

namespace {

constexpr NamedValue<ShotNoiseMode> kShotNoiseModes[] = {
    {ShotNoiseMode::Auto, "auto"}, {ShotNoiseMode::Poisson, "poisson"}, {ShotNoiseMode::None, "none"}};

// Shortest text that reads back as the same double, so attributes neither lose nor invent digits.
std::string format_number(double value) { return exact_number(value); }

std::string format_bool(bool value) { return value ? "true" : "false"; }

std::string join_ptypes(const std::vector<int>& ptypes) {
  std::string joined;
  for (int type : ptypes) joined += (joined.empty() ? "" : ",") + std::to_string(type);
  return joined;
}

// The stem a multi-file snapshot's pieces share: "snap_005.3.hdf5" and "snap_005.hdf5" -> "snap_005".
fs::path snapshot_stem(const fs::path& path) {
  std::string text = fs::weakly_canonical(path).string();
  const std::string hdf5 = ".hdf5";
  if (text.size() > hdf5.size() && text.compare(text.size() - hdf5.size(), hdf5.size(), hdf5) == 0)
    text.resize(text.size() - hdf5.size());
  const auto dot = text.find_last_of('.');
  if (dot != std::string::npos && dot + 1 < text.size() &&
      std::all_of(text.begin() + static_cast<std::ptrdiff_t>(dot) + 1, text.end(),
                  [](unsigned char c) { return std::isdigit(c); }))
    text.resize(dot);
  return text;
}

// An output must not replace the input, nor any piece of the snapshot the input names.
void check_not_input(const std::string& option, const std::string& output, const std::string& input) {
  if (fs::weakly_canonical(output) == fs::weakly_canonical(input) ||
      snapshot_stem(output) == snapshot_stem(input))
    throw Error(option, "'" + output + "' would overwrite the input '" + input + "'");
}

// Checked before any work starts so that an hour-long run does not end in a refused write.
void check_writable_output(const std::string& option, const std::string& path, bool overwrite) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status)) {
    if (fs::is_directory(status)) throw Error(path, "is a directory, not a file (" + option + ")");
    if (!overwrite) throw Error(path, "exists; use --overwrite to replace it");
  }
  check_output_folder(path);
}

}  // namespace

const char* to_string(ShotNoiseMode s) { return name_of(kShotNoiseModes, s); }
ShotNoiseMode parse_shot_noise_mode(const std::string& name, const std::string& where) {
  return value_of(kShotNoiseModes, name, where);
}

int parse_rsd_axis(const std::string& name, const std::string& where) {
  const std::string word = lower_case(name);
  if (word == "all") return kEveryAxis;
  if (word != "x" && word != "y" && word != "z")
    throw Error(where, "'" + name + "' is not one of x, y, z, all");
  return parse_axis(name, where);
}


namespace {

// The options that only shape the bispectrum, refused with --no-bispectrum when they ask for anything
// but their default (docs/conventions.md: Power only).
void refuse_bispectrum_options(const MeasureParams& p) {
  const auto refuse = [](const char* option, const std::string& what) {
    throw Error(option, what + "; not with --no-bispectrum (the power spectra alone)");
  };
  if (p.open_triangles) refuse("--open-triangles", "bins triangles");
  if (p.kmax > 0) refuse("--kmax", "ends the bispectrum shells (P is measured up to k_Ny)");
  if (p.allow_aliasing) refuse("--allow-aliasing", "allows a bispectrum --kmax above N k_f/3");
  if (p.shapes) refuse("--shapes", "writes the shape sets of the bispectrum");
  if (!p.combinations.empty()) refuse("--combinations", "chooses bispectra");
  if (p.shell_grid != ShellGridChoice::Auto) refuse("--shell-grid", "is the grid of the shell fields");
  if (p.precision != Precision::Single) refuse("--precision", "is the floating type of the shell fields");
}

}  // namespace

int MeasureParams::los_axis() const { return los ? *los : rsd_axis ? *rsd_axis : 2; }

void MeasureParams::validate() const {
  if (input.empty()) throw Error("--input", "is required (the snapshot or mesh file to measure)");
  if (output.empty())
    throw Error("--output", "is required (the HDF5 result file; --text only adds a text table beside it)");
  validate_settings();

  const auto input_path = [this](int k) {
    return k == 0 ? input : more_inputs[static_cast<std::size_t>(k - 1)].input;
  };
  for (int k = 0; k < n_inputs(); ++k) check_not_input("--output", output, input_path(k));
  check_writable_output("--output", output, overwrite);
  if (!text.empty()) {
    // --text writes two tables: TEXT and its power-spectrum twin, or that twin alone without the
    // bispectrum (docs/conventions.md: Output file).
    for (const std::string& table : text_table_paths(text, bispectrum)) {
      for (int k = 0; k < n_inputs(); ++k) check_not_input("--text", table, input_path(k));
      if (fs::weakly_canonical(table) == fs::weakly_canonical(output))
        throw Error("--text", "'" + table + "' is also the --output file");
      check_writable_output("--text", table, overwrite);
    }
  }
  for (const std::string& table : shape_files()) {
    check_not_input("--shapes", table, input);
    check_writable_output("--shapes", table, overwrite);
  }
}

void MeasureParams::validate_settings() const {
  const auto require_finite = [](const char* option, double value) {
    if (!std::isfinite(value)) throw Error(option, "must be a finite number");
  };
  const bool particle_format = is_particle_format(format);
  if (ngrid < 0 || (ngrid != 0 && (ngrid < 4 || ngrid % 2 != 0)))
    throw Error("--ngrid", "must be an even number >= 4, got " + std::to_string(ngrid));
  if (ngrid == 0 && particle_format)
    throw Error("--ngrid",
                std::string("is required for particle input (--format ") + to_string(format) + ")");
  require_finite("--box", box);
  if (box < 0) throw Error("--box", "must be >= 0 (0: from the file), got " + format_number(box));
  require_finite("--dk", dk);
  if (dk <= 0) throw Error("--dk", "must be > 0 (bin width in units of k_f), got " + format_number(dk));
  require_finite("--kmin", kmin);
  if (kmin < 0) throw Error("--kmin", "must be >= 0 (0: dk/2), got " + format_number(kmin));
  require_finite("--kmax", kmax);
  if (kmax < 0)
    throw Error("--kmax", "must be >= 0 (0: the largest edge <= N k_f/3), got " + format_number(kmax));
  if (kmax > 0 && kmax <= kmin)
    throw Error("--kmax",
                "must be larger than --kmin (" + format_number(kmin) + "), got " + format_number(kmax));
  if (ptypes.empty()) throw Error("--ptype", "must name at least one particle type");
  for (int type : ptypes)
    if (type < 0 || type > 5) throw Error("--ptype", "particle types are 0..5, got " + std::to_string(type));
  require_finite("--mass-min", mass_min);
  require_finite("--mass-max", mass_max);
  if (mass_min < 0) throw Error("--mass-min", "must be >= 0 M_sun/h, got " + format_number(mass_min));
  if (mass_max < 0)
    throw Error("--mass-max", "must be >= 0 M_sun/h (0: no limit), got " + format_number(mass_max));
  if (mass_max > 0 && mass_max <= mass_min)
    throw Error("--mass-max", "must be larger than --mass-min (" + format_number(mass_min) + "), got " +
                                  format_number(mass_max));
  if (!columns.empty() && format != InputFormat::Auto && format != InputFormat::Hdf5Columns)
    throw Error("--columns", std::string("names HDF5 datasets; not for --format ") + to_string(format));
  if (format == InputFormat::Hdf5Columns && columns.position.empty())
    throw Error("--columns", "is required for --format hdf5-columns (e.g. position=Pos,weight=Mass)");
  if (fnl) require_finite("--fnl", *fnl);
  if (threads < 0)
    throw Error("--threads", "must be >= 0 (0: all cores available), got " + std::to_string(threads));
  require_finite("--memory-budget", memory_budget_gb);
  if (memory_budget_gb < 0)
    throw Error("--memory-budget", "must be >= 0 GB (0: no limit), got " + format_number(memory_budget_gb));
  if (chunk_particles < 0)
    throw Error("--chunk-particles", "must be >= 0 (0: sized by --memory-budget), got " + std::to_string(chunk_particles));

  if (more_inputs[0].input.empty() && !more_inputs[1].input.empty())
    throw Error("--input3", "needs --input2 (the inputs are A = --input, B = --input2, C = --input3)");
  for (int k = 0; k < 2; ++k)
    if (more_inputs[static_cast<std::size_t>(k)].input.empty() && more_inputs[static_cast<std::size_t>(k)].any_setting())
      throw Error("--input" + std::to_string(k + 2), "is required by the settings given for input " +
                                                         std::to_string(k + 2) + " (--mas" + std::to_string(k + 2) +
                                                         " and the like)");
  if (!combinations.empty() && n_inputs() == 1)
    throw Error("--combinations", "needs several inputs (--input2, --input3)");
  if (shapes && n_inputs() > 1)
    throw Error("--shapes", "writes the shape sets of one input's bispectrum; not with --input2");
  for (std::size_t k = 0; k < multipoles.size(); ++k) {
    const int ell = multipoles[k];
    if (!is_multipole_order(ell))
      throw Error("--multipoles", "ell = " + std::to_string(ell) + " is not one of " + multipole_orders_text());
    if (std::find(multipoles.begin(), multipoles.begin() + static_cast<std::ptrdiff_t>(k), ell) !=
        multipoles.begin() + static_cast<std::ptrdiff_t>(k))
      throw Error("--multipoles", "ell = " + std::to_string(ell) + " is listed twice");
  }
  if (rsd_all_axes && n_inputs() > 1)
    throw Error("--rsd-axis", "all measures one input; it cannot be combined with --input2 or --input3");
  if (rsd_all_axes && los)
    throw Error("--los", "cannot be given with --rsd-axis all (the line of sight is each axis in turn)");
  if (!bispectrum) refuse_bispectrum_options(*this);
  const std::string letters = std::string("ABC").substr(0, static_cast<std::size_t>(n_inputs()));
  for (std::size_t c = 0; c < combinations.size(); ++c) {
    const std::string& combo = combinations[c];
    if (combo.size() != 3)
      throw Error("--combinations", "'" + combo + "' is not three letters (one input per sorted leg, e.g. AAB)");
    for (const char letter : combo)
      if (letters.find(letter) == std::string::npos)
        throw Error("--combinations", "'" + combo + "' names input '" + std::string(1, letter) + "'; the inputs are " +
                                          letters);
    if (std::find(combinations.begin(), combinations.begin() + static_cast<std::ptrdiff_t>(c), combo) !=
        combinations.begin() + static_cast<std::ptrdiff_t>(c))
      throw Error("--combinations", "'" + combo + "' is listed twice");
  }
  // Each further input's own settings, named with its number (--mass-min2).
  for (int k = 1; k < n_inputs(); ++k) {
    try {
      for_input(k).validate_settings();
    } catch (const Error& e) {
      static const char* const per_input[] = {"--format",     "--dataset", "--mesh-kind", "--mas",
                                              "--interlace",  "--shot-noise", "--ptype",  "--catalog",
                                              "--weight",     "--mass-min", "--mass-max", "--columns"};
      const std::string& where = e.where();
      const bool own = std::find(std::begin(per_input), std::end(per_input), where) != std::end(per_input);
      throw Error(own ? where + std::to_string(k + 1) : where, e.what());
    }
  }
}

int MeasureParams::n_inputs() const {
  if (more_inputs[0].input.empty()) return 1;
  return more_inputs[1].input.empty() ? 2 : 3;
}

MeasureParams MeasureParams::for_input(int which) const {
  MeasureParams p = *this;
  p.more_inputs = {};
  p.combinations.clear();
  if (which == 0) return p;
  const InputOverrides& o = more_inputs[static_cast<std::size_t>(which - 1)];
  p.input = o.input;
  if (o.format) p.format = *o.format;
  if (o.dataset) p.dataset = *o.dataset;
  if (o.mesh_kind) p.mesh_kind = *o.mesh_kind;
  if (o.mas) p.mas = *o.mas;
  if (o.interlace) p.interlace = *o.interlace;
  if (o.shot_noise) p.shot_noise = *o.shot_noise;
  if (o.ptypes) p.ptypes = *o.ptypes;
  if (o.catalog) p.catalog = *o.catalog;
  if (o.weight) p.weight = *o.weight;
  if (o.mass_min) p.mass_min = *o.mass_min;
  if (o.mass_max) p.mass_max = *o.mass_max;
  if (o.columns) p.columns = *o.columns;
  return p;
}

std::vector<std::string> MeasureParams::combinations_measured() const {
  if (!combinations.empty()) return combinations;
  const std::string letters = std::string("ABC").substr(0, static_cast<std::size_t>(n_inputs()));
  std::vector<std::string> all;
  for (const char a : letters)
    for (const char b : letters)
      for (const char c : letters) all.push_back(std::string{a, b, c});
  return all;
}

std::vector<std::string> MeasureParams::shape_files() const {
  return shapes ? shape_set_paths(output, paper_generic_pairs()) : std::vector<std::string>{};
}

std::vector<std::pair<std::string, std::string>> MeasureParams::as_attributes() const {
  std::vector<std::pair<std::string, std::string>> attributes = {
      {"input", input},
      {"format", to_string(format)},
      {"dataset", dataset},
      {"mesh-kind", to_string(mesh_kind)},
      {"ngrid", std::to_string(ngrid)},
      {"box", format_number(box)},
      {"mas", to_string(mas)},
      {"interlace", format_bool(interlace)},
      {"deconvolve", deconvolve ? format_bool(*deconvolve) : "auto"},
      {"dk", format_number(dk)},
      {"kmin", format_number(kmin)},
      {"kmax", format_number(kmax)},
      {"open-triangles", format_bool(open_triangles)},
      {"allow-aliasing", format_bool(allow_aliasing)},
      {"length-unit", to_string(length_unit)},
      {"override-header", format_bool(override_header)},
      {"shot-noise", to_string(shot_noise)},
      {"ptype", join_ptypes(ptypes)},
      {"catalog", to_string(catalog)},
      {"weight", to_string(weight)},
      {"mass-min", format_number(mass_min)},
      {"mass-max", format_number(mass_max)},
      {"columns", to_string(columns)},
      {"fnl", fnl ? format_number(*fnl) : ""},
      {"seed", seed ? std::to_string(*seed) : ""},
      {"template", fnl_template ? to_string(*fnl_template) : ""},
      {"fields-made-by", fields_made_by.value_or("")},
      {"output", output},
      {"text", text},
      {"shapes", format_bool(shapes)},
      {"overwrite", format_bool(overwrite)},
      {"quiet", format_bool(quiet)},
      {"precision", to_string(precision)},
      {"shell-grid", to_string(shell_grid)},
      {"threads", std::to_string(threads)},
      {"cache-dir", cache_dir},
      {"memory-budget", format_number(memory_budget_gb)},
      {"chunk-particles", std::to_string(chunk_particles)},
      {"los", los ? axis_name(*los) : ""},
      {"multipoles", join_ptypes(multipoles)},
      {"rsd-axis", rsd_all_axes ? "all"
                   : rsd_axis   ? axis_name(*rsd_axis)
                                : ""},
      {"no-bispectrum", format_bool(!bispectrum)},
      {"config", config_file},
  };
  // The other inputs' settings before "config", which stays last.
  std::vector<std::pair<std::string, std::string>> more;
  for (std::size_t k = 0; k < more_inputs.size(); ++k) {
    const InputOverrides& o = more_inputs[k];
    const std::string n = std::to_string(k + 2);
    more.insert(more.end(),
                      {{"input" + n, o.input},
                       {"format" + n, o.format ? to_string(*o.format) : ""},
                       {"dataset" + n, o.dataset ? *o.dataset : ""},
                       {"mesh-kind" + n, o.mesh_kind ? to_string(*o.mesh_kind) : ""},
                       {"mas" + n, o.mas ? to_string(*o.mas) : ""},
                       {"interlace" + n, o.interlace ? format_bool(*o.interlace) : ""},
                       {"shot-noise" + n, o.shot_noise ? to_string(*o.shot_noise) : ""},
                       {"ptype" + n, o.ptypes ? join_ptypes(*o.ptypes) : ""},
                       {"catalog" + n, o.catalog ? to_string(*o.catalog) : ""},
                       {"weight" + n, o.weight ? to_string(*o.weight) : ""},
                       {"mass-min" + n, o.mass_min ? format_number(*o.mass_min) : ""},
                       {"mass-max" + n, o.mass_max ? format_number(*o.mass_max) : ""},
                       {"columns" + n, o.columns ? to_string(*o.columns) : ""}});
  }
  std::string combos;
  for (const std::string& c : combinations) combos += (combos.empty() ? "" : ",") + c;
  more.emplace_back("combinations", combos);
  attributes.insert(attributes.end() - 1, more.begin(), more.end());
  return attributes;
}

}  // namespace bispec
