// `bispec shapes`: the tables of `combine` for any single output (docs/conventions.md: Realization suites).
#include "bispec/combine/run_shapes.hpp"

#include <cmath>
#include <filesystem>

#include "bispec/combine/combined.hpp"
#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/log.hpp"
#include "bispec/io/atomic_output.hpp"
#include "bispec/io/hdf5_handle.hpp"
#include "bispec/io/measurement_writer.hpp"
#include "bispec/version.hpp"

namespace bispec {

std::vector<std::pair<double, double>> ShapesParams::generic_pairs() const {
  return generic.empty() ? paper_generic_pairs() : generic;
}

std::string ShapesParams::stem() const { return output.empty() ? input : output; }

std::vector<std::string> ShapesParams::output_files() const {
  return shape_set_paths(stem(), generic_pairs());
}

void ShapesParams::validate() const {
  if (input.empty()) throw Error("--input", "is required (a `bispec measure` or `bispec combine` output)");
  for (const auto& [k1, k2] : generic)
    if (!(k1 > 0 && k2 > 0 && std::isfinite(k1) && std::isfinite(k2)))
      throw Error("--generic", "wavenumbers must be > 0 (h/Mpc)");
  if (!std::filesystem::exists(input)) throw Error(input, "no such file");
  if (std::filesystem::is_directory(input)) throw Error(input, "is a directory, not a measurement file");
  for (const std::string& file : output_files()) {
    const std::filesystem::path folder = std::filesystem::path(file).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))
      throw Error(file, "cannot be written: directory '" + folder.string() + "' does not exist");
    ensure_can_write(file, overwrite);
  }
}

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
    if (combined) {
      const CombinedMeasurement c = read_combined_hdf5(params.input);
      notes.push_back("combined file: " + std::to_string(c.n_realizations) + " realization(s), " +
                      std::to_string(c.bispectrum.size()) + " triangles");
      const auto written = write_shape_set_tables(c, params.stem(), params.generic_pairs(), params.overwrite);
      notes.insert(notes.end(), written.begin(), written.end());
    } else {
      const Measurement m = read_measurement_hdf5(params.input);
      notes.push_back("measurement: " + std::to_string(m.bispectrum.size()) + " triangles");
      const auto written = write_shape_set_tables(m, params.stem(), params.generic_pairs(), params.overwrite);
      notes.insert(notes.end(), written.begin(), written.end());
    }
  });
  for (const std::string& note : notes) log.info(note);
}

}  // namespace bispec
