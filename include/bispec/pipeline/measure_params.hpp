#pragma once
// Every option of `bispec measure` (docs/conventions.md: Command line and Performance options) in one typed struct. Flags and an INI file fill
// the same struct; validate() rejects inconsistent values before any work starts.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bispec/assign/mass_assignment_scheme.hpp"
#include "bispec/core/named_choice.hpp"
#include "bispec/input/input_choices.hpp"
#include "bispec/math/primordial_templates.hpp"
#include "bispec/shells/shell_choices.hpp"

namespace bispec {

enum class ShotNoiseMode { Auto, Poisson, None };

// A second or third input (docs/conventions.md: Command line, cross-spectra): its path, and the
// per-input settings given for it (--mas2 ...); an unset one is the first input's.
struct InputOverrides {
  std::string input;  // empty: no such input
  std::optional<InputFormat> format;
  std::optional<std::string> dataset;
  std::optional<MeshKind> mesh_kind;
  std::optional<MassAssignment> mas;
  std::optional<bool> interlace;
  std::optional<ShotNoiseMode> shot_noise;
  std::optional<std::vector<int>> ptypes;
  std::optional<CatalogKind> catalog;
  std::optional<WeightChoice> weight;
  std::optional<double> mass_min, mass_max;
  std::optional<CatalogColumns> columns;
  // Whether any per-input setting is given.
  bool any_setting() const {
    return format || dataset || mesh_kind || mas || interlace || shot_noise || ptypes || catalog || weight ||
           mass_min || mass_max || columns;
  }
};

struct MeasureParams {
  std::string input;
  InputFormat format = InputFormat::Auto;
  std::string dataset;        // mesh dataset name; empty: the file's only 3-D dataset
  MeshKind mesh_kind = MeshKind::Delta;
  int ngrid = 0;              // required for particles; from the dataset for a mesh
  double box = 0;             // Mpc/h; 0: from the file
  MassAssignment mas = MassAssignment::CIC;
  bool interlace = false;
  std::optional<bool> deconvolve;  // unset: on for particles, off for a mesh (docs/conventions.md: Mass assignment)
  double dk = 3;              // bin width in units of k_f
  double kmin = 0;            // h/Mpc; 0: Δk/2
  double kmax = 0;            // h/Mpc; 0: largest edge <= N k_f / 3
  bool open_triangles = false;
  bool allow_aliasing = false;
  LengthUnit length_unit = LengthUnit::Auto;
  // --override-header: use --box and --length-unit even where they contradict the input's header,
  // and wrap positions outside the box they give (otherwise both are errors).
  bool override_header = false;
  ShotNoiseMode shot_noise = ShotNoiseMode::Auto;
  std::vector<int> ptypes = {1};  // Gadget particle types read
  CatalogKind catalog = CatalogKind::Group;
  WeightChoice weight = WeightChoice::Auto;
  double mass_min = 0;            // M_sun/h; objects of a group catalogue with mass_min <= M < mass_max
  double mass_max = 0;            // 0: no upper limit
  CatalogColumns columns;
  std::optional<double> fnl;      // label a member (docs/conventions.md: Realization suites); overrides the header
  std::optional<long long> seed;
  std::optional<PrimordialTemplate> fnl_template;  // --template: labels fnl's template; overrides the header
  std::optional<std::string> fields_made_by;  // what made the particles, for plots; overrides the input's
  std::string output;         // HDF5 result
  std::string text;           // optional text table
  bool shapes = false;        // also OUT.equilateral.txt, ... beside OUT.h5 (docs/conventions.md: Realization suites)
  bool overwrite = false;
  bool quiet = false;
  Precision precision = Precision::Single;  // of the shell fields (accumulation is always double)
  ShellGridChoice shell_grid = ShellGridChoice::Auto;
  int threads = 0;            // per rank; 0: the cores this rank may use
  std::string cache_dir;      // triangle-count cache; empty: under the user's cache folder
  double memory_budget_gb = 0;  // per rank; 0: no limit
  long long chunk_particles = 0;  // per rank per chunk of a streamed read; 0: from the budget
  std::string config_file;    // the INI file the values came from, if any
  std::array<InputOverrides, 2> more_inputs;  // inputs B and C (--input2, --input3 ...)
  std::vector<std::string> combinations;      // bispectra of several inputs, e.g. "AAB"; empty: all
  // Redshift space (docs/conventions.md: Redshift space): the line of sight of the multipoles (0, 1, 2
  // for x, y, z; unset: the --rsd-axis, else z) and the multipoles ell measured (empty: none).
  std::optional<int> los;
  std::vector<int> multipoles;
  // Particles moved along this axis by v_los / (a H) before assignment (unset: real space).
  std::optional<int> rsd_axis;
  // --rsd-axis all: measured along x, y and z in turn (the line of sight each time that axis); the
  // usual tables hold the mean over the three, the groups power_los_x ... each axis's own.
  bool rsd_all_axes = false;
  // --no-bispectrum sets it false: the power spectra alone (docs/conventions.md: Power only), with no
  // triangle counts, shell fields or triangle sums.
  bool bispectrum = true;

  // --rsd-axis given (one axis or all): the particles need velocities.
  bool in_redshift_space() const { return rsd_axis.has_value() || rsd_all_axes; }

  // The axis mu is measured against: --los, else --rsd-axis, else z.
  int los_axis() const;

  // 1, 2 or 3: the inputs given.
  int n_inputs() const;
  // The settings of input `which` (0 = A): these with the input's own path and overrides.
  MeasureParams for_input(int which) const;
  // The bispectrum combinations measured: `combinations`, or every assignment of the inputs'
  // letters to the three sorted legs (AAA, AAB, ABA, ABB, BAA, ...) in that order.
  std::vector<std::string> combinations_measured() const;

  // Throws bispec::Error naming the option for any invalid or missing value, and for an output
  // that exists without `overwrite`. Looks at the file system only, so every rank agrees.
  void validate() const;
  // The part of validate() that needs no files: ranges and combinations of the measurement settings
  // (for inputs already in memory, which have no --input and no --output).
  void validate_settings() const;
  // The shape-set tables --shapes writes beside --output (none without it).
  std::vector<std::string> shape_files() const;
  // (name, value) pairs of every option as given, for the output's attributes and the log. Names
  // are the INI keys (long flag names without "--"); a value parses back through --config, "" means
  // "not given" (deconvolve unset is "auto"). Some names equal docs/conventions.md: Output file root attributes that hold
  // the resolved numbers (ngrid, kmin, ...): write these pairs where they cannot collide with them.
  std::vector<std::pair<std::string, std::string>> as_attributes() const;
};

const char* to_string(ShotNoiseMode s);
ShotNoiseMode parse_shot_noise_mode(const std::string& name, const std::string& where = "");
// --rsd-axis: x, y, z as 0, 1, 2, or all (case-insensitive) as kEveryAxis.
constexpr int kEveryAxis = 3;
int parse_rsd_axis(const std::string& name, const std::string& where = "");

}  // namespace bispec
