// `bispec shapes`: the tables of `combine` for any single output (docs/conventions.md: Realization suites).
#include "bispec/combine/run_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bispec/combine/combined.hpp"
#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/log.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/version.hpp"

namespace bispec {

std::vector<std::pair<double, double>> ShapesParams::generic_pairs() const {
  return generic.empty() ? paper_generic_pairs() : generic;
}

std::string ShapesParams::stem() const {
  if (!output.empty()) return output;
  if (combination.empty()) return input;
  return without_hdf5_extension(input) + "." + combination;
}

std::vector<std::string> ShapesParams::output_files() const {
  return shape_set_paths(stem(), generic_pairs());
}

void ShapesParams::validate() const {
  if (input.empty()) throw Error("--input", "is required (a `bispec measure` or `bispec combine` output)");
  if (!combination.empty() && (combination.size() != 3 || combination.find_first_not_of("ABC") != std::string::npos))
    throw Error("--combination", "'" + combination + "' is not three of the letters A, B, C (e.g. AAB)");
  for (const auto& [k1, k2] : generic)
    if (!(k1 > 0 && k2 > 0 && std::isfinite(k1) && std::isfinite(k2)))
      throw Error("--generic", "wavenumbers must be > 0 (h/Mpc)");
  if (!std::filesystem::exists(input)) throw Error(input, "no such file");
  if (std::filesystem::is_directory(input)) throw Error(input, "is a directory, not a measurement file");
  for (const std::string& file : output_files()) {
    check_output_folder(file);
    ensure_can_write(file, overwrite);
  }
}

namespace {

// The measurement as one input's file: bispectrum_XYZ (--combination) as its bispectrum, the binning
// of its power groups; a file of one input as it is.
Measurement selected_spectra(Measurement m, const ShapesParams& params) {
  if (!m.bispectrum_measured)
    throw Error(params.input, "holds power spectra only (measured with --no-bispectrum); shape sets need its "
                              "bispectrum");
  const std::string list = combination_letters(m);
  if (!m.several_inputs()) {
    if (!params.combination.empty())
      throw Error("--combination", params.input +
                                       " is a measurement of one input; --combination chooses among the "
                                       "bispectra of --input2/--input3");
    return m;
  }
  if (params.combination.empty())
    throw Error(params.input, "holds the bispectra of several inputs (" + list +
                                  "); choose one with --combination, e.g. --combination " +
                                  m.bispectra.front().key.letters);
  const auto chosen = std::find_if(m.bispectra.begin(), m.bispectra.end(),
                                   [&](const auto& b) { return b.key.letters == params.combination; });
  if (chosen == m.bispectra.end())
    throw Error("--combination", params.combination + " is not measured in " + params.input +
                                     " (its combinations: " + list + ")");
  // The chosen bispectrum as one input's, with the binning of the first power group (every group has
  // the same bins).
  m.bispectra = {{{}, chosen->table}};
  m.power_spectra = {{{}, m.power_spectra.front().table}};
  std::string inputs;
  for (const InputSummary& in : m.inputs)
    if (params.combination.find(in.letter) != std::string::npos)
      inputs += (inputs.empty() ? "" : ", ") + in.letter + " = " + in.input;
  m.input = params.input + " (bispectrum_" + params.combination + "; " + inputs + ")";
  return m;
}

}  // namespace

void run_shapes(const ShapesParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  log.info(std::string("bispec ") + version_string + " shapes: " + params.input);
  std::vector<std::string> notes;
  collective_try(comm, [&] {
    if (!log.is_root()) return;
    params.validate();
    // A combined file says how many realizations it averages; a measurement does not.
    bool combined = false;
    {
      const h5::Id file = h5::open_file(params.input);
      combined = h5::has_attribute(file.get(), "n_realizations");
    }
    if (combined && !params.combination.empty())
      throw Error("--combination", params.input + " is a combined file (one bispectrum per row set)");
    if (combined) {
      const CombinedMeasurement c = read_combined_hdf5(params.input);
      notes.push_back("combined file: " + std::to_string(c.n_realizations) + " realization(s), " +
                      std::to_string(c.bispectrum.size()) + " triangles");
      const auto written = write_shape_set_tables(c, params.stem(), params.generic_pairs(), params.overwrite);
      notes.insert(notes.end(), written.begin(), written.end());
    } else {
      const Measurement m = selected_spectra(read_measurement_hdf5(params.input), params);
      const std::string what = params.combination.empty() ? "measurement" : "bispectrum_" + params.combination;
      notes.push_back(what + ": " + std::to_string(m.bispectrum().size()) + " triangles");
      const auto written = write_shape_set_tables(m, params.stem(), params.generic_pairs(), params.overwrite);
      notes.insert(notes.end(), written.begin(), written.end());
    }
  });
  for (const std::string& note : notes) log.info(note);
}

}  // namespace bispec
