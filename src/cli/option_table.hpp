#pragma once
// The option-table machinery every subcommand's parser shares (internal to src/cli): one table per
// subcommand drives the flag parser, the INI parser and the --help text, so they cannot disagree.
// Value parsers throw Error(what) without a where; apply_option() adds the flag or FILE:LINE.
#include <algorithm>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bispec/cli/options.hpp"
#include "bispec/core/error.hpp"

namespace bispec::cli {

std::string trim(const std::string& text);
bool starts_with(const std::string& text, const std::string& prefix);
// "a, b,c" → {"a", "b", "c"}; an empty entry is an Error.
std::vector<std::string> split_commas(const std::string& text);
// A Gadget particle-type list: "0,1,4" or "all", sorted; a repeated type is an Error.
std::vector<int> parse_ptypes(const std::string& text);
long long parse_long(const std::string& text);
int parse_int(const std::string& text);
double parse_double(const std::string& text);
// "K1,K2": two wavenumbers in h/Mpc (a generic shape set's sides).
std::pair<double, double> parse_pair(const std::string& text);
// One of the words parse_bool takes (true, false, yes, no, 1, 0, any case).
bool is_boolean_word(const std::string& text);
// Optimal-string-alignment distance: a swapped pair of letters ("ngird") counts as one edit.
std::size_t edit_distance(const std::string& a, const std::string& b);

// One option of a subcommand whose settings live in a struct P. A table of these drives the flag and
// the INI parser and the --help text alike, so they cannot disagree.
template <class P>
struct OptionSpec {
  const char* name;     // long flag without "--", also the INI key
  // nullptr: a switch (a boolean), true when given alone; "--flag=no", "--flag no" and the INI line
  // "flag = no" set it explicitly.
  const char* metavar;
  const char* help;
  void (*apply)(P&, const std::string& value);
};
template <class P>
using OptionTable = std::vector<OptionSpec<P>>;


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
// With `positionals` null every argument must be an option; otherwise the tokens that do not start
// with "--" (and every token after a lone "--") are collected there, in order.
template <class P>
P parse_options(const OptionTable<P>& table, const std::string& subcommand,
                const std::vector<std::string>& args, std::vector<std::string>* positionals = nullptr) {
  struct GivenFlag {
    const OptionSpec<P>* spec;
    std::string flag;
    std::string value;
  };
  const std::string see_help = " (see bispec " + subcommand + " --help)";
  std::vector<GivenFlag> given;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& token = args[i];
    if (positionals && token == "--") {
      positionals->insert(positionals->end(), args.begin() + static_cast<std::ptrdiff_t>(i) + 1, args.end());
      break;
    }
    if (positionals && !starts_with(token, "--")) {
      positionals->push_back(token);
      continue;
    }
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
      // A switch: alone it is true; the next word sets it when that word is a boolean, so that
      // "--interlace no" means what "--interlace=no" and the INI line "interlace = no" mean.
      value = i + 1 < args.size() && is_boolean_word(args[i + 1]) ? args[++i] : "true";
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

}  // namespace bispec::cli

namespace bispec::cli {

// The flat ΛCDM and primordial parameters (docs/conventions.md: Initial conditions and Default cosmology) as options of any settings struct with a
// `cosmology` member (bispec ics, bispec suite).
template <class P>
OptionTable<P> cosmology_options() {
  return {
      {"h", "H", "H0 / (100 km/s/Mpc) (default 0.7)",
       [](P& p, const std::string& v) { p.cosmology.h = parse_double(v); }},
      {"omega-m", "OM", "matter density today, flat LCDM (default 0.279)",
       [](P& p, const std::string& v) { p.cosmology.omega_m = parse_double(v); }},
      {"omega-b", "OB", "baryon density today (default 0.0462)",
       [](P& p, const std::string& v) { p.cosmology.omega_b = parse_double(v); }},
      {"ns", "NS", "primordial spectral index (default 0.96)",
       [](P& p, const std::string& v) { p.cosmology.ns = parse_double(v); }},
      {"A-phi", "A", "Delta^2_phi at k0 = 0.02/Mpc (default 7.96e-10)",
       [](P& p, const std::string& v) { p.cosmology.A_phi = parse_double(v); }},
      {"sigma8", "S8", "normalise to this sigma8(z=0) instead of --A-phi",
       [](P& p, const std::string& v) { p.cosmology.sigma8 = parse_double(v); }},
      {"T-cmb", "K", "CMB temperature for EH98 (default 2.7255)",
       [](P& p, const std::string& v) { p.cosmology.T_cmb = parse_double(v); }},
  };
}

// `first` followed by `rest`: option tables built from parts.
template <class P>
OptionTable<P> joined(OptionTable<P> first, const OptionTable<P>& rest) {
  first.insert(first.end(), rest.begin(), rest.end());
  return first;
}

}  // namespace bispec::cli
