#include <sstream>
#include <string>
#include <vector>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/pipeline/memory_estimate.hpp"
#include "measure_stages.hpp"

namespace bispec {

void write_outputs(const Measurement& m, const MeasureParams& params, const Log& log, double t_start,
                   MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  StageTimer write_timer(log, comm, "write");
  std::vector<std::string> shape_notes;
  collective_try(comm, [&] {
    if (rank != 0) return;
    // Refuse before writing anything, so that a refused text file cannot leave a new HDF5 file behind.
    if (!params.output.empty()) ensure_can_write(params.output, params.overwrite);
    if (!params.text.empty())
      for (const std::string& table : text_table_paths(params.text, params.bispectrum))
        ensure_can_write(table, params.overwrite);
    for (const std::string& table : params.shape_files()) ensure_can_write(table, params.overwrite);
    if (!params.output.empty()) write_measurement_hdf5(m, params.output, params.overwrite);
    if (!params.text.empty()) write_measurement_text(m, params.text, params.overwrite);
    if (params.shapes) shape_notes = write_shape_set_tables(m, params.output, paper_generic_pairs(), params.overwrite);
  });
  for (const std::string& note : shape_notes) log.info(note);
  write_timer.done(params.output);

  double peak = peak_memory_bytes(), peak_max = 0;
  MPI_Reduce(&peak, &peak_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
  const bool several = m.several_inputs();
  const bool along_axes = m.los == "all";
  std::ostringstream done;
  done << "done: ";
  if (!m.bispectrum_measured)
    done << "no bispectrum (--no-bispectrum), ";
  else
    done << m.bispectra.front().table.size() << " triangles"
         << (several ? " in each of " + std::to_string(m.bispectra.size()) + " combinations, " : ", ");
  done << m.power_spectra.front().table.size() << " P bins" << (along_axes ? " (the mean over x, y, z)" : "")
       << " in " << MPI_Wtime() - t_start
       << " s; peak memory per rank " << gigabytes(peak_max);
  log.info(done.str());
}

}  // namespace bispec
