#include "bispec/theory/theory_params.hpp"

#include <cmath>
#include <filesystem>

#include "bispec/core/error.hpp"
#include "bispec/core/atomic_output.hpp"

namespace bispec {

const char* to_string(TheoryAction action) {
  switch (action) {
    case TheoryAction::summary:
      return "summary";
    case TheoryAction::power:
      return "power";
    case TheoryAction::bispectrum:
      return "bispectrum";
  }
  return "?";
}

TheoryAction parse_theory_action(const std::string& name) {
  for (const TheoryAction action : {TheoryAction::summary, TheoryAction::power, TheoryAction::bispectrum})
    if (name == to_string(action)) return action;
  throw Error(name,
              "unknown theory action; known actions: summary, power, bispectrum (see bispec theory --help)");
}

namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

}  // namespace

bool TheoryParams::hdf5_output() const {
  const std::string extension = std::filesystem::path(output).extension().string();
  return extension == ".h5" || extension == ".hdf5";
}

void TheoryParams::validate() const {
  if (kir && !one_loop) throw Error("--kir", "needs --one-loop");
  if (kir && !(std::isfinite(*kir) && *kir >= 1e-5 && *kir <= 1))
    throw Error("--kir", "must be in [1e-5, 1] h/Mpc");
  if (one_loop && action == TheoryAction::bispectrum) {
    if (primordial != PrimordialTemplate::local)
      throw Error("--one-loop",
                  "the one-loop bispectrum needs --template local (its trispectrum, paper eq. 3)");
    // B112^II, the only term that needs the cutoff, is ∝ fNL² (docs/conventions.md: Theory); --from
    // takes fNL from the file and a default cutoff from its box.
    if (!kir && from.empty() && fnl.value_or(0.0) != 0)
      throw Error(
          "--kir",
          "is required with --one-loop --triangles when --fnl is not 0 (the infrared cutoff of B112II)");
  }
  if (fnl && !std::isfinite(*fnl)) throw Error("--fnl", "must be finite");
  if (loop_resolution < 1 || loop_resolution > 64) throw Error("--loop-resolution", "must be in [1, 64]");
  if (z && !(std::isfinite(*z) && *z > -1)) throw Error("--z", "must be > -1");
  if (!z && from.empty()) throw Error("--z", "is required (the redshift of the prediction)");
  cosmology.validate();

  if (action == TheoryAction::power) {
    if (!kmin) throw Error("--kmin", "is required");
    if (!kmax) throw Error("--kmax", "is required");
    if (!nk) throw Error("--nk", "is required");
    if (!(*kmin > 0)) throw Error("--kmin", "must be > 0");
    if (!(*kmax > *kmin)) throw Error("--kmax", "must be > --kmin");
    if (*nk < 2) throw Error("--nk", "must be >= 2");
    // The one-loop integrals start at q = 1e-6 h/Mpc (one_loop_power.hpp); beyond k ~ 10 h/Mpc one-loop
    // PT has no meaning and the (q, p) quadrature grows with k.
    if (one_loop && *kmin < 1e-5) throw Error("--kmin", "must be >= 1e-5 h/Mpc with --one-loop");
    if (one_loop && *kmax > 10) throw Error("--kmax", "must be <= 10 h/Mpc with --one-loop");
  }
  if (!power_table.empty() && transfer != "eh98")
    throw Error("--power-table", "replaces --transfer: give one of them");
  if (!power_table.empty() && cosmology.sigma8)
    throw Error("--power-table", "fixes the amplitude: --sigma8 cannot be given with it");
  if (action == TheoryAction::bispectrum) {
    if (triangles.empty() == from.empty())
      throw Error("--triangles", "give exactly one of --triangles TRI.txt and --from MEAS.h5");
    // The bins' fundamental triangles are known only from the measurement's grid and shells.
    if (bin_average && from.empty())
      throw Error("--bin-average", "needs --from MEAS.h5 (a table of sides has no bins to average over)");
  }
  if (action != TheoryAction::summary) {
    if (output.empty()) throw Error("--output", "is required");
    for (const std::string& input : {from, triangles, transfer, power_table})
      if (!input.empty() && same_file(output, input))
        throw Error(output, "is also an input of this run; choose another --output");
    check_output_folder(output);
    ensure_can_write(output, overwrite);
  }
}

}  // namespace bispec
