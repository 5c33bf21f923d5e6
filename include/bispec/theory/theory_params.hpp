#pragma once
// Settings of `bispec theory summary|power|bispectrum` (SPEC §11), filled from flags or an INI file
// by cli/options (one option table per action).
#include <optional>
#include <string>

#include "bispec/theory/cosmology.hpp"

namespace bispec {

enum class TheoryAction { summary, power, bispectrum };
const char* to_string(TheoryAction action);
// "summary", "power" or "bispectrum"; anything else throws bispec::Error naming it and listing these.
TheoryAction parse_theory_action(const std::string& name);

struct TheoryParams {
  TheoryAction action = TheoryAction::summary;
  std::optional<double> z;  // required, except with --from (default: the measurement's redshift)
  CosmologyParams cosmology;
  std::string transfer = "eh98";  // eh98 | eh98-nowiggle | FILE (CAMB transfer table)
  double fnl = 0;
  bool one_loop = false;  // refused until the one-loop terms exist

  // power
  std::optional<double> kmin, kmax;
  std::optional<int> nk;
  // bispectrum: exactly one of these
  std::string triangles, from;

  std::string output;
  bool overwrite = false;
  std::string config_file;

  // Ranges, required options, and the output file rules of SPEC §6 (an existing output needs
  // --overwrite; the output may not be one of the inputs). Throws bispec::Error naming the flag or file.
  void validate() const;
};

}  // namespace bispec
