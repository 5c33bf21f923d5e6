#pragma once
// The result of one `bispec measure` run: the rows and attributes of docs/conventions.md: Output file, as held on the root
// rank before writing.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bispec/core/provenance.hpp"
#include "bispec/estimate/multipole_orders.hpp"
#include "bispec/math/primordial_templates.hpp"

namespace bispec {

// Columns kept by name: the multipoles, whose names come from the list of orders
// (estimate/multipole_orders.hpp). A column not measured is absent (or empty).
using NamedColumns = std::map<std::string, std::vector<double>>;

// What identifies a power-spectrum row (a shell), in measurements and combined files alike.
struct PowerRows {
  std::vector<double> k_lo, k_hi, k_center, k_eff;  // h/Mpc
  std::vector<std::int64_t> n_modes;
  std::size_t size() const { return k_center.size(); }
};

struct PowerSpectrumTable : PowerRows {
  std::vector<double> P;  // (Mpc/h)^3
  // Multipoles about the line of sight, shot noise subtracted, P{ell}, and their Gaussian variances,
  // P{ell}_var_gauss (docs/conventions.md: Redshift space), for the orders measured: reached through
  // power_multipole().
  NamedColumns multipoles;
  std::size_t size() const { return P.size(); }
};

// What identifies a triangle row, in measurements and combined files alike (docs/conventions.md: Output file and Realization suites).
struct TriangleRows {
  std::vector<int> i1, i2, i3;
  std::vector<double> k1, k2, k3;              // bin centres, h/Mpc
  std::vector<double> k1_eff, k2_eff, k3_eff;  // effective triangle, h/Mpc
  std::vector<double> cos12_eff;
  std::vector<std::int64_t> ntri;              // ordered fundamental triangles
  std::size_t size() const { return i1.size(); }
};

struct BispectrumTable : TriangleRows {
  // P_k1 P_k2 P_k3: the power of each leg's shell (formerly P1 P2 P3; docs/conventions.md: Output file).
  std::vector<double> B, B_shot, Q, P_k1, P_k2, P_k3, var_gauss;
  // B{ell}_{j}: L_ell(mu) on sorted leg j, shot noise subtracted, its shot noise B{ell}_{j}_shot and
  // Gaussian variance B{ell}_{j}_var_gauss (docs/conventions.md: Redshift space), for the orders
  // measured: reached through bispectrum_multipole(). B0_1 = B.
  NamedColumns multipoles;
  std::size_t size() const { return B.size(); }
};

// A multipole column of a table: created empty by the first two, an empty one returned by the
// last two when absent.
std::vector<double>& power_multipole(PowerSpectrumTable& table, int ell,
                                     MultipolePart part = MultipolePart::value);
std::vector<double>& bispectrum_multipole(BispectrumTable& table, int ell, int leg,
                                          MultipolePart part = MultipolePart::value);
const std::vector<double>& power_multipole(const PowerSpectrumTable& table, int ell,
                                           MultipolePart part = MultipolePart::value);
const std::vector<double>& bispectrum_multipole(const BispectrumTable& table, int ell, int leg,
                                                MultipolePart part = MultipolePart::value);
// The column `name` of `columns`, or an empty one.
const std::vector<double>& named_column(const NamedColumns& columns, const std::string& name);

// One input of a measurement of several fields (docs/conventions.md: Output file).
struct InputSummary {
  std::string letter;  // "A", "B", "C": the names of the spectra's groups use these
  std::string input;
  std::string mas;     // "none" for a mesh
  bool interlacing = false;
  std::uint64_t n_particles = 0;
  double shot_noise = 0;  // P_shot of this input alone
  std::string shot_noise_mode;
};

// What a spectrum is of (docs/conventions.md: Output file): the letters of its legs' inputs, "A" for
// one input and "AA", "AB", "AAB", ... for several; and, with --rsd-axis all, the axis ("x", "y", "z")
// of a line of sight measured apart (empty for the mean over them, and for every other spectrum).
// Its multipoles are columns of its table, named by order and leg.
struct SpectrumKey {
  std::string letters = "A";
  std::string axis;
  SpectrumKey() = default;
  SpectrumKey(std::string letters_, std::string axis_ = {})  // NOLINT: a key from its letters
      : letters(std::move(letters_)), axis(std::move(axis_)) {}
  SpectrumKey(const char* letters_) : letters(letters_) {}  // NOLINT: a key from its letters
  bool operator==(const SpectrumKey& o) const { return letters == o.letters && axis == o.axis; }
  bool operator!=(const SpectrumKey& o) const { return !(*this == o); }
};

// A spectrum of a measurement: its key and its rows.
template <class Table>
struct Spectrum {
  SpectrumKey key;
  Table table;
};

struct Measurement {
  // Root attributes of docs/conventions.md: Output file.
  double box_size = 0;
  int ngrid = 0;
  int shell_grid = 0;             // M: the grid of the shell fields and triangle sums (ngrid or below)
  std::uint64_t n_particles = 0;  // 0 for a mesh
  std::string mas;
  bool interlacing = false;
  double dk = 0, kmin = 0, kmax = 0;  // dk in units of k_f; kmin, kmax (edges) in h/Mpc
  double shot_noise = 0;              // P_shot used
  std::string shot_noise_mode;        // "poisson" or "none"
  // "x", "y" or "z" when multipoles were measured; "all" with --rsd-axis all; else empty.
  std::string los;
  // P bins whose measured power before subtraction, V Σ|δ|²/M, is below P_shot (P < 0 after it): the
  // particles are less noisy than a Poisson sample, e.g. an evolved lattice (docs/conventions.md:
  // Estimators). Written as `shot_noise_exceeds_power`, with `shot_noise_warning` when > 0.
  int shot_noise_exceeds_power = 0;
  std::string shot_noise_warning;
  double redshift = 0;
  std::string input;
  int n_ranks = 1;
  std::string version;
  std::optional<double> fnl;
  PrimordialTemplate fnl_template = PrimordialTemplate::local;  // written with fnl; absent: local
  std::optional<long long> seed;
  FieldProvenance provenance;  // root attributes fields_made_by, fields_* (when known)
  // False for the power spectra alone (--no-bispectrum, docs/conventions.md: Power only): the
  // bispectra are not written, and the file has only the power groups (root attribute
  // `bispectrum_measured` = 0).
  bool bispectrum_measured = true;
  // Every option as used (written as attributes of the group "options").
  std::vector<std::pair<std::string, std::string>> options;

  // Several inputs: each one's summary (the root attributes above are input A's). Empty for one.
  std::vector<InputSummary> inputs;
  // Every spectrum measured, in the file's order (spectrum_group names each one's group): one
  // input's "A" (then, with --rsd-axis all, its mean, followed by "A" along x, y and z); several
  // inputs' P of every pair and B of every combination. Deques, so that a reference to one spectrum
  // stays valid while others are added.
  std::deque<Spectrum<PowerSpectrumTable>> power_spectra;
  std::deque<Spectrum<BispectrumTable>> bispectra;

  // The spectrum `key` (by default one input's, or the mean over the lines of sight). The first two
  // add it, empty, when absent; the last two then return an empty table.
  PowerSpectrumTable& power(const SpectrumKey& key = {});
  BispectrumTable& bispectrum(const SpectrumKey& key = {});
  const PowerSpectrumTable& power(const SpectrumKey& key = {}) const;
  const BispectrumTable& bispectrum(const SpectrumKey& key = {}) const;
  bool several_inputs() const { return !inputs.empty(); }
};

// The file's group of a spectrum (docs/conventions.md: Output file): `power` and `bispectrum` for one
// input, power_los_x, bispectrum_los_x, ... for its lines of sight measured apart, power_AB,
// bispectrum_AAB, ... for several inputs. `kind` is "power" or "bispectrum".
std::string spectrum_group(const Measurement& m, const SpectrumKey& key, const std::string& kind);

// The letters of every bispectrum, comma-separated ("AAB,ABB,BBB"): the root attribute `combinations`
// of a measurement of several inputs.
std::string combination_letters(const Measurement& m);

}  // namespace bispec
