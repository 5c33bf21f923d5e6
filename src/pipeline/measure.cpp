#include "bispec/pipeline/measure.hpp"

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/log.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/estimate/line_of_sight_mean.hpp"
#include "bispec/version.hpp"
#include "measure_plan.hpp"
#include "measure_source.hpp"
#include "measure_stages.hpp"

namespace bispec {

namespace {

Measurement new_measurement(const MeasureParams& params, MPI_Comm comm) {
  int n_ranks = 1;
  MPI_Comm_size(comm, &n_ranks);
  Measurement m;
  m.input = params.input;
  m.n_ranks = n_ranks;
  m.version = version_string;
  m.options = params.as_attributes();
  return m;
}

void log_banner(const Log& log, const MeasureParams& params, int threads, MPI_Comm comm) {
  int n_ranks = 1;
  MPI_Comm_size(comm, &n_ranks);
  std::ostringstream banner;
  banner << "bispec " << version_string << " measure: " << n_ranks << " rank(s), " << threads << " thread(s) each, "
         << (params.bispectrum ? "shell fields in " + std::string(to_string(params.precision)) + " precision"
                               : std::string("power spectra only"));
  log.info(banner.str());
}

// The threads of the run, logged in the banner; the caller sets them for its own lifetime
// (ScopedThreads).
int start_run(const Log& log, const MeasureParams& params, MPI_Comm comm) {
  const int threads = resolve_threads(params.threads, comm);
  log_banner(log, params, threads, comm);
  warn_if_oversubscribed(threads, log, comm);
  return threads;
}

// Every spectrum of the sources (nothing written): plan → fields → power → counts and geometry →
// bispectrum sums → assemble (measure_stages.hpp), the same stages for one input and several. A plan
// without the bispectrum (docs/conventions.md: Power only) goes from the power stage to assemble.
Measurement estimate(std::vector<MeasureSource> sources, Measurement m, const MeasureParams& params, const Log& log,
                     MPI_Comm comm) {
  record_first_input(m, sources.front(), params);
  const MeasurePlan plan = plan_measurement(sources, params, log, comm);
  DensityFields fields = density_fields(sources, plan, log, comm);
  const InputSpectra spectra = power_spectra(sources, fields, plan, m, log, comm);
  if (!plan.bispectrum) {
    fields = {};  // freed before assemble, as the shell stages would
    assemble_measurement(m, sources, plan, spectra, TriangleGeometry(), BispectrumSums());
    return m;
  }
  reduce_to_shell_grid(fields, plan, log, comm);
  const ShellModes shells = collect_shell_modes(plan.shell_layout, plan.shell_binning);
  const TriangleGeometry geometry = triangle_geometry(plan, shells, log, comm);
  const BispectrumSums sums = bispectrum_sums(fields, plan, shells, log, comm);
  assemble_measurement(m, sources, plan, spectra, geometry, sums);
  return m;
}

// --rsd-axis all (docs/conventions.md: Redshift space): the source moved into redshift space along x,
// y and z in turn and measured with that axis as the line of sight, then averaged.
Measurement estimate_each_axis(MeasureSource source, const Measurement& m, const MeasureParams& params,
                               const Log& log, MPI_Comm comm) {
  std::vector<Measurement> runs;
  for (int axis = 0; axis < 3; ++axis) {
    MeasureParams along = params;
    along.rsd_all_axes = false;
    along.rsd_axis = axis;
    // The particles with their velocities, copied for each axis but the last.
    MeasureSource moved = axis < 2 ? source : std::move(source);
    moved.params.rsd_all_axes = false;
    moved.params.rsd_axis = axis;
    move_to_redshift_space(moved, log, comm);
    std::vector<MeasureSource> one;
    one.push_back(std::move(moved));
    runs.push_back(estimate(std::move(one), m, along, log, comm));
  }
  return mean_over_lines_of_sight(runs);
}

// The estimate from the sources, then the write stage.
Measurement measure_sources(std::vector<MeasureSource> sources, Measurement m, const MeasureParams& params,
                            const Log& log, double t_start, MPI_Comm comm) {
  Measurement result = params.rsd_all_axes
                           ? estimate_each_axis(std::move(sources.front()), m, params, log, comm)
                           : estimate(std::move(sources), std::move(m), params, log, comm);
  write_outputs(result, params, log, t_start, comm);
  return result;
}

}  // namespace

Measurement run_measure(const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = MPI_Wtime();
  const ScopedThreads threads(start_run(log, params, comm));
  std::vector<MeasureSource> sources = read_sources(params, log, comm);
  Measurement m = new_measurement(params, comm);
  return measure_sources(std::move(sources), std::move(m), params, log, t_start, comm);
}

Measurement measure_particles(ParticleInput particles, const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = MPI_Wtime();
  const ScopedThreads threads(start_run(log, params, comm));
  Measurement m = new_measurement(params, comm);
  if (m.input.empty()) m.input = particles.info.path;
  std::vector<MeasureSource> sources;
  sources.push_back(particle_source(std::move(particles), params, log, comm));
  return measure_sources(std::move(sources), std::move(m), params, log, t_start, comm);
}

Measurement measure_mesh(const MeshArray& mesh, const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = MPI_Wtime();
  const ScopedThreads threads(start_run(log, params, comm));
  std::vector<MeasureSource> sources;
  sources.push_back(mesh_source(mesh, params));
  Measurement m = new_measurement(params, comm);
  m.input = mesh.label;
  return measure_sources(std::move(sources), std::move(m), params, log, t_start, comm);
}

namespace {

// An Error on every rank when `mesh` was painted on other slabs than those of `comm`. Collective.
void check_painted_slabs(const PaintedMesh& mesh, MPI_Comm comm) {
  const SlabLayout mine = mesh.plain.layout();
  const SlabLayout plan = make_slab_layout(mine.n, comm);
  if (any_rank_failed(comm, plan.local_n0 == mine.local_n0 && plan.local_0_start == mine.local_0_start))
    throw Error(mesh.info.path, "painted on other slabs than this communicator's; measure it with the comm= it "
                                "was painted on");
}

}  // namespace

Measurement measure_painted(const PaintedMesh& mesh, const MeasureParams& params, MPI_Comm comm) {
  check_painted_slabs(mesh, comm);
  const Log log(comm, params.quiet);
  const double t_start = MPI_Wtime();
  const ScopedThreads threads(start_run(log, params, comm));
  std::vector<MeasureSource> sources;
  sources.push_back(painted_source(mesh, params));
  Measurement m = new_measurement(params, comm);
  if (m.input.empty()) m.input = mesh.info.path;
  return measure_sources(std::move(sources), std::move(m), params, log, t_start, comm);
}

Measurement measure_memory_inputs(std::vector<MemoryInput> inputs, const MeasureParams& params, MPI_Comm comm) {
  if (static_cast<int>(inputs.size()) != params.n_inputs())
    throw Error("--input2", std::to_string(inputs.size()) + " inputs in memory but " +
                                std::to_string(params.n_inputs()) + " labelled");
  for (const MemoryInput& input : inputs)
    if (input.painted) check_painted_slabs(*input.painted, comm);
  const Log log(comm, params.quiet);
  const double t_start = MPI_Wtime();
  const ScopedThreads threads(start_run(log, params, comm));
  std::vector<MeasureSource> sources;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const MeasureParams own = params.for_input(static_cast<int>(k));
    if (inputs[k].painted)
      sources.push_back(painted_source(*inputs[k].painted, own));
    else
      sources.push_back(inputs[k].mesh ? mesh_source(*inputs[k].mesh, own)
                                       : particle_source(std::move(inputs[k].particles), own, log, comm));
    sources.back().field = static_cast<int>(k);
    sources.back().tracer = static_cast<int>(k);
  }
  on_one_mesh(sources);
  Measurement m = new_measurement(params, comm);
  return measure_sources(std::move(sources), std::move(m), params, log, t_start, comm);
}

}  // namespace bispec
