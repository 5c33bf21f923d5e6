#pragma once
// Settings of `bispec theory summary|power|bispectrum` (docs/conventions.md: Theory), filled from flags or an INI file
// by cli/options (one option table per action).
#include <optional>
#include <string>

#include "bispec/theory/cosmology.hpp"
#include "bispec/math/primordial_templates.hpp"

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
  std::string power_table;        // a linear P(k) table at z = 0 instead: T and A_phi from it
  // Default 0; with --from, the file's `fnl` attribute when it has one.
  std::optional<double> fnl;
  PrimordialTemplate primordial = PrimordialTemplate::local;  // --template: the shape of B0
  // --template was given; otherwise bispectrum --from takes the file's `fnl_template` (absent: local).
  bool primordial_given = false;
  bool one_loop = false;  // power: P22 P13 P12 (one_loop_power.hpp); bispectrum: one_loop_bispectrum.hpp
  // bispectrum --one-loop: the infrared cutoff of B112^II (h/Mpc); default 2π/box_size of --from.
  std::optional<double> kir;
  int loop_resolution = 1;  // quadrature panels multiplier of the one-loop integrals
  // power: Kaiser's P_ell; bispectrum: the tree-level multipoles B{ell}_{leg}, for every order of
  // kMultipoleOrders (redshift_space.hpp)
  bool rsd = false;
  // bispectrum --from: add B0_bin, B112_bin, B_tree_bin, averaged over each bin's fundamental triangles
  // (binned_tree_level.hpp)
  bool bin_average = false;

  // power
  std::optional<double> kmin, kmax;
  std::optional<int> nk;
  // bispectrum: exactly one of these (--from: a measurement, docs/conventions.md: Output file, or combined, docs/conventions.md: Realization suites, file)
  std::string triangles, from;

  std::string output;  // T.h5 or T.hdf5: HDF5, one dataset per column; anything else: a text table
  bool overwrite = false;
  bool quiet = false;  // no progress lines on stderr (the summary and the tables are the results)
  std::string config_file;

  // Ranges, required options, and the output file rules of docs/conventions.md: Command line (an existing output needs
  // --overwrite; the output may not be one of the inputs). Throws bispec::Error naming the flag or file.
  void validate() const;
  bool hdf5_output() const;
};

}  // namespace bispec
