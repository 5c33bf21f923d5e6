#include "bispec/pipeline/measure.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/core/log.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/estimate/bispectrum.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/io/atomic_output.hpp"
#include "bispec/io/geometry_cache.hpp"
#include "bispec/io/input_format.hpp"
#include "bispec/io/measurement_writer.hpp"
#include "bispec/io/mesh_hdf5.hpp"
#include "bispec/io/particle_reader.hpp"
#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/memory_estimate.hpp"
#include "bispec/shells/shell_modes.hpp"
#include "bispec/triangles/shell_groups.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

std::string format_memory(double bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f GB", bytes / 1e9);
  return text;
}

// Decides P_shot (docs/conventions.md: Estimators): none for a mesh or for particles still near a lattice under `auto`.
ShotNoise choose_shot_noise(ShotNoiseMode mode, bool particles, bool lattice, double n_effective, double volume) {
  ShotNoise shot;
  shot.poisson = mode == ShotNoiseMode::Poisson || (mode == ShotNoiseMode::Auto && particles && !lattice);
  if (shot.poisson) {
    if (!(n_effective > 0)) throw Error("--shot-noise", "Poisson shot noise needs particles");
    shot.nbar = n_effective / volume;
    shot.p_shot = volume / n_effective;
  }
  return shot;
}

// Rank 0 looks at the file; a rank that saw another format would read it with another reader.
InputFormat resolve_format(const MeasureParams& params, MPI_Comm comm) {
  if (params.format != InputFormat::Auto) return params.format;
  return static_cast<InputFormat>(
      root_decides<int>(comm, [&] { return static_cast<int>(detect_format(params.input)); }));
}

}  // namespace

namespace {

// What the read stage hands the estimator: a mesh to read slab by slab, or this rank's particles.
struct Source {
  bool is_mesh = false;
  MeshInfo mesh;
  const MeshArray* mesh_array = nullptr;  // a mesh in memory instead of `mesh`
  ParticleInput particles;
  int ngrid = 0;
  double box = 0;
  bool lattice = false;
  double n_effective = 0;
};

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
  banner << "bispec " << version_string << " measure: " << n_ranks << " rank(s), " << threads
         << " thread(s) each, shell fields in " << to_string(params.precision) << " precision";
  log.info(banner.str());
}

// Threads and the banner; returns the start time.
double start_run(const Log& log, const MeasureParams& params, MPI_Comm comm) {
  const double t_start = MPI_Wtime();
  const int threads = resolve_threads(params.threads, comm);
  set_threads(threads);
  log_banner(log, params, threads, comm);
  warn_if_oversubscribed(threads, log, comm);
  return t_start;
}

// The particle half of the read stage's bookkeeping, shared by files and particles in memory.
void take_particle_info(Source& source, Measurement& m) {
  const SnapshotInfo& info = source.particles.info;
  source.box = info.box;
  // PM-evolved lattice ICs keep sub-Poisson discreteness noise too (docs/conventions.md: Evolution).
  source.lattice = info.lattice_ics || info.lattice_evolved;
  source.n_effective = info.n_effective;
  m.n_particles = info.n_total;
  m.redshift = info.redshift;
  m.fnl = info.fnl;
  m.seed = info.seed;
  m.provenance = info.provenance;
}

Measurement estimate(Source source, Measurement m, const MeasureParams& params, const Log& log, double t_start,
                     MPI_Comm comm);

}  // namespace

Measurement run_measure(const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = start_run(log, params, comm);

  const InputFormat format = resolve_format(params, comm);
  Source source;
  source.is_mesh = format == InputFormat::MeshHdf5;
  Measurement m = new_measurement(params, comm);
  source.ngrid = params.ngrid;
  {
    StageTimer timer(log, comm, "read");
    if (source.is_mesh) {
      MeshInfo& mesh = source.mesh;
      mesh = read_mesh_info(params.input, params.dataset, comm);
      if (source.ngrid != 0 && source.ngrid != mesh.ngrid) {
        throw Error(params.input, "mesh is " + std::to_string(mesh.ngrid) + "^3 but --ngrid " +
                                      std::to_string(source.ngrid) + " was given");
      }
      source.ngrid = mesh.ngrid;
      source.box = params.box > 0 ? params.box : mesh.box;
      m.redshift = mesh.redshift;
      m.fnl = mesh.fnl;
      m.seed = mesh.seed;
      timer.done("mesh " + std::to_string(source.ngrid) + "^3");
    } else {
      if (source.ngrid == 0) throw Error("--ngrid", "required for particle input");
      ParticleReadOptions options;
      options.length_unit = params.length_unit;
      options.box_override = params.box;
      options.ptypes = params.ptypes;
      source.particles = read_particles(format, params.input, options, comm);
      take_particle_info(source, m);
      const SnapshotInfo& info = source.particles.info;
      std::ostringstream detail;
      detail << info.n_total << " particles from " << info.files.size() << " file(s), box " << source.box
             << " Mpc/h";
      if (info.n_wrapped > 0) detail << ", " << info.n_wrapped << " wrapped into the box";
      timer.done(detail.str());
    }
  }
  return estimate(std::move(source), std::move(m), params, log, t_start, comm);
}

Measurement measure_particles(ParticleInput particles, const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = start_run(log, params, comm);
  if (params.ngrid == 0) throw Error("--ngrid", "required for particle input");
  Source source;
  source.ngrid = params.ngrid;
  source.particles = std::move(particles);
  Measurement m = new_measurement(params, comm);
  if (m.input.empty()) m.input = source.particles.info.path;
  take_particle_info(source, m);
  if (params.box > 0) source.box = params.box;
  return estimate(std::move(source), std::move(m), params, log, t_start, comm);
}

Measurement measure_mesh(const MeshArray& mesh, const MeasureParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  const double t_start = start_run(log, params, comm);
  if (params.ngrid != 0 && params.ngrid != mesh.ngrid)
    throw Error(mesh.label, "mesh is " + std::to_string(mesh.ngrid) + "^3 but --ngrid " +
                                std::to_string(params.ngrid) + " was given");
  Source source;
  source.is_mesh = true;
  source.mesh_array = &mesh;
  source.ngrid = mesh.ngrid;
  source.box = params.box > 0 ? params.box : mesh.box;
  if (!(source.box > 0)) throw Error(mesh.label, "needs a box size > 0 (Mpc/h)");
  Measurement m = new_measurement(params, comm);
  m.input = mesh.label;
  m.redshift = mesh.redshift;
  m.fnl = mesh.fnl;
  m.seed = mesh.seed;
  return estimate(std::move(source), std::move(m), params, log, t_start, comm);
}

namespace {

Measurement estimate(Source source, Measurement m, const MeasureParams& params, const Log& log, double t_start,
                     MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool is_mesh = source.is_mesh;
  const int ngrid = source.ngrid;
  const double box = source.box;
  const bool lattice = source.lattice;
  const double n_effective = source.n_effective;
  MeshInfo& mesh = source.mesh;
  ParticleInput& particles = source.particles;
  if (params.fnl) m.fnl = params.fnl;
  if (params.seed) m.seed = params.seed;
  if (params.fields_made_by) m.provenance.made_by = *params.fields_made_by;

  const Binning binning =
      make_binning(ngrid, box, params.dk, params.kmin, params.kmax, params.allow_aliasing);
  const SlabLayout layout = make_slab_layout(ngrid, comm);
  {
    std::ostringstream msg;
    msg << "grid " << ngrid << "^3, box " << box << " Mpc/h, k_f = " << binning.kf() << " h/Mpc, "
        << binning.n_power << " P bins, " << binning.n_bispec << " B bins up to kmax = " << binning.kmax()
        << " h/Mpc";
    log.info(msg.str());
  }

  const std::vector<Triangle> triangles = make_triangles(binning, params.open_triangles);
  // Rank 0's cache folder (from the option or its environment) and rank 0's look into it hold for
  // every rank: whether the counts are cached changes the shell-group plan, and ranks with different
  // plans meet in mismatched all-to-alls (node-local caches, array jobs racing on a shared one).
  const std::string cache_dir = root_decides<std::string>(comm, [&] { return resolve_cache_dir(params.cache_dir); });
  FftPlanning planning;
  planning.wisdom_dir = cache_dir;  // measured FFTW plans kept beside the triangle counts
  planning.quiet = params.quiet;
  planning.threads = omp_get_max_threads();  // as start_run set them
  const std::string cache_file = cache_dir.empty() ? "" : geometry_cache_file(cache_dir, binning, triangles);
  // Read before the plan, so that a damaged cache file (recomputed) is planned for as no cache.
  std::optional<TriangleGeometry> cached;
  if (!cache_file.empty()) cached = load_geometry(cache_file, binning, triangles, log, comm);
  ShellGroupPlan groups;
  {
    // Predicted peak per rank (the largest slab and share), before the large allocations.
    const std::size_t mine = is_mesh ? 0 : particles.particles.size();
    unsigned long long most_particles = mine, largest_slab = static_cast<unsigned long long>(layout.local_n0);
    MPI_Allreduce(MPI_IN_PLACE, &most_particles, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    MPI_Allreduce(MPI_IN_PLACE, &largest_slab, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    SlabLayout widest = layout;
    widest.local_n0 = static_cast<std::ptrdiff_t>(largest_slab);
    widest.alloc_complex = widest.local_n0 * widest.n * widest.nz_complex();
    const MemoryEstimate memory =
        estimate_memory(widest, binning.n_bispec, static_cast<std::size_t>(most_particles),
                        !is_mesh && !particles.particles.mass.empty(), params.interlace && !is_mesh,
                        params.precision, cached.has_value());
    log.info("memory estimate per rank: " + format_memory(memory.peak()) + " (assignment " +
             format_memory(memory.assignment) + ", triangle counts " +
             (cached ? std::string("cached") : format_memory(memory.triangle_counts)) + ", bispectrum " +
             format_memory(memory.bispectrum) + ")");
    groups = plan_shell_groups(widest, binning.n_bispec, params.precision, memory, params.memory_budget_gb * 1e9);
    // The cost of groups: shell FFTs redone for every pass that does not hold them yet. The counts
    // build 3 fields per shell, then 2 (one of them kept from the first stage without groups).
    const auto describe = [&](const char* stage, int size, double bytes, bool counts) {
      const auto passes = group_passes(triangles, binning.n_bispec, size);
      const std::size_t ffts = counts ? shell_builds(passes, 3) + shell_builds(passes, 2) : shell_builds(passes, 1);
      log.info(std::string("memory budget ") + format_memory(params.memory_budget_gb * 1e9) + ": " + stage +
               " in shell groups of " + std::to_string(size) + " (" + std::to_string(passes.size()) + " passes, " +
               std::to_string(ffts) + " shell FFTs instead of " + std::to_string((counts ? 4 : 1) * binning.n_bispec) +
               "), " + format_memory(bytes) + " per rank");
    };
    if (groups.counts > 0) describe("triangle counts", groups.counts, groups.counts_bytes, true);
    if (groups.bispectrum > 0) describe("bispectrum", groups.bispectrum, groups.bispectrum_bytes, false);
  }

  // Density contrast in Fourier space.
  SlabField<double> delta =
      !is_mesh          ? density_modes_from_particles(std::move(particles.particles), layout, box, params, log, comm)
      : source.mesh_array ? density_modes_from_array(*source.mesh_array, layout, params, log, comm)
                          : density_modes_from_mesh(mesh, layout, params, log, comm);

  const double volume = box * box * box;
  const ShotNoise shot = choose_shot_noise(params.shot_noise, !is_mesh, lattice, n_effective, volume);

  StageTimer power_timer(log, comm, "power spectrum");
  const PowerSpectrumTable power = measure_power_spectrum(delta, binning, shot.p_shot, comm);
  power_timer.done();
  const ShotNoiseExcess excess = shot_noise_excess(power, shot.p_shot);
  if (excess.bins > 0) {
    std::ostringstream warning;
    warning << "P_shot = " << short_number(shot.p_shot, 4) << " (Mpc/h)^3 exceeds the measured power in "
            << excess.bins << " of " << power.size() << " P bins, from k = " << short_number(excess.first_k, 4)
            << " h/Mpc: these particles are less noisy than a Poisson sample (a displaced or evolved lattice?); "
               "consider --shot-noise none (docs/conventions.md: Estimators)";
    log.info("warning: " + warning.str());
    m.shot_noise_warning = warning.str();
  }
  m.shot_noise_exceeds_power = excess.bins;

  const ShellModes shells = collect_shell_modes(layout, binning);

  StageTimer geometry_timer(log, comm, "triangle counts");
  const TriangleGeometry geometry =
      cached ? *cached : compute_triangle_geometry(layout, binning, shells, triangles, comm, groups.counts, {}, planning);
  if (!cached && !cache_file.empty() && rank == 0) store_geometry(cache_file, binning, triangles, geometry, log);
  geometry_timer.done(std::to_string(triangles.size()) + " triangle bins, " +
                      (cached ? "from the cache " + cache_file
                              : (groups.counts > 0 ? "in shell groups of " + std::to_string(groups.counts)
                                                   : std::to_string(4 * binning.n_bispec) + " unit-shell FFTs") +
                                    (cache_file.empty() ? "" : ", cached in " + cache_file)));

  StageTimer bispectrum_timer(log, comm, "bispectrum");
  BispectrumWork work;
  const std::vector<double> sums =
      bispectrum_mode_sums(delta, binning, shells, triangles, params.precision, comm, groups.bispectrum, &work,
                           planning);
  {
    // The slowest rank's split, and the kernel's rate per rank (the stage against its FFTs).
    double slowest[3] = {work.plan_seconds, work.shell_seconds, work.kernel_seconds};
    MPI_Allreduce(MPI_IN_PLACE, slowest, 3, MPI_DOUBLE, MPI_MAX, comm);
    double flops = work.kernel_flops;
    MPI_Allreduce(MPI_IN_PLACE, &flops, 1, MPI_DOUBLE, MPI_SUM, comm);
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    std::ostringstream detail;
    detail << (groups.bispectrum > 0 ? "in shell groups of " + std::to_string(groups.bispectrum)
                                     : std::to_string(binning.n_bispec) + " shell FFTs")
           << "; FFTW planning " << short_number(slowest[0], 3) << " s, shell fields "
           << short_number(slowest[1], 3) << " s, kernel " << short_number(slowest[2], 3) << " s";
    if (slowest[2] > 0)
      detail << " (" << short_number(flops / ranks / slowest[2] / 1e9, 3) << " GFLOP/s per rank)";
    bispectrum_timer.done(detail.str());
  }

  m.box_size = box;
  m.ngrid = ngrid;
  m.mas = is_mesh ? "none" : to_string(params.mas);
  m.interlacing = params.interlace && !is_mesh;
  m.dk = binning.dk_f;
  m.kmin = binning.lo(0) * binning.kf();
  m.kmax = binning.kmax();
  m.shot_noise = shot.p_shot;
  m.shot_noise_mode = shot.poisson ? "poisson" : "none";
  m.power = power;
  m.bispectrum = assemble_bispectrum(triangles, binning, geometry, sums, power, shot);

  StageTimer write_timer(log, comm, "write");
  std::vector<std::string> shape_notes;
  collective_try(comm, [&] {
    if (rank != 0) return;
    // Refuse before writing anything, so that a refused text file cannot leave a new HDF5 file behind.
    if (!params.output.empty()) ensure_can_write(params.output, params.overwrite);
    if (!params.text.empty()) ensure_can_write(params.text, params.overwrite);
    if (!params.text.empty()) ensure_can_write(power_table_path(params.text), params.overwrite);
    for (const std::string& table : params.shape_files()) ensure_can_write(table, params.overwrite);
    if (!params.output.empty()) write_measurement_hdf5(m, params.output, params.overwrite);
    if (!params.text.empty()) write_measurement_text(m, params.text, params.overwrite);
    if (params.shapes) shape_notes = write_shape_set_tables(m, params.output, paper_generic_pairs(), params.overwrite);
  });
  for (const std::string& note : shape_notes) log.info(note);
  write_timer.done(params.output);

  double peak = peak_memory_bytes(), peak_max = 0;
  MPI_Reduce(&peak, &peak_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
  std::ostringstream done;
  done << "done: " << m.bispectrum.size() << " triangles, " << power.size() << " P bins in "
       << MPI_Wtime() - t_start << " s; peak memory per rank " << format_memory(peak_max);
  log.info(done.str());
  return m;
}

}  // namespace

}  // namespace bispec
