#include "measure_plan.hpp"

#include <omp.h>

#include <algorithm>
#include <sstream>

#include "bispec/core/collective.hpp"
#include "bispec/core/format.hpp"
#include "bispec/output/geometry_cache.hpp"
#include "bispec/shells/shell_grid.hpp"
#include "bispec/triangles/shell_groups.hpp"

namespace bispec {

char input_letter(std::size_t k) { return "ABC"[k]; }

std::array<int, 3> legs_of(const std::string& letters) {
  return {letters[0] - 'A', letters[1] - 'A', letters[2] - 'A'};
}

std::string MeasurePlan::input_label(std::size_t k, const std::string& before, const std::string& after) const {
  return several() ? before + input_letter(k) + after : std::string();
}

namespace {

// `layout` with the largest slab of any rank (collective), for the per-rank memory estimate.
SlabLayout widest_slab(const SlabLayout& layout, MPI_Comm comm) {
  unsigned long long largest = static_cast<unsigned long long>(layout.local_n0);
  MPI_Allreduce(MPI_IN_PLACE, &largest, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
  SlabLayout widest = layout;
  widest.local_n0 = static_cast<std::ptrdiff_t>(largest);
  widest.alloc_complex = widest.local_n0 * widest.n * widest.nz_complex();
  return widest;
}

// The mesh's binning and the shell grid (docs/conventions.md: Shells): the smallest exact one
// below the mesh, or the mesh.
void plan_grids(MeasurePlan& plan, const MeasureParams& params, const Log& log, MPI_Comm comm) {
  const Binning& binning = plan.binning =
      make_binning(plan.ngrid, plan.box, params.dk, params.kmin, params.kmax, params.allow_aliasing);
  plan.layout = make_slab_layout(plan.ngrid, comm);
  {
    std::ostringstream msg;
    msg << "grid " << plan.ngrid << "^3, box " << plan.box << " Mpc/h, k_f = " << binning.kf() << " h/Mpc, "
        << binning.n_power << " P bins";
    if (plan.bispectrum) msg << ", " << binning.n_bispec << " B bins up to kmax = " << binning.kmax() << " h/Mpc";
    log.info(msg.str());
  }
  if (!plan.bispectrum) {
    log.info("power spectra only (--no-bispectrum): no shell grid, triangle counts or bispectrum sums");
    plan.shell_n = plan.ngrid;
    plan.shell_binning = binning;
    plan.shell_layout = plan.layout;
    return;
  }
  plan.shell_n = shell_grid_size(binning, params.shell_grid, params.kmax);
  plan.reduced = plan.shell_n < plan.ngrid;
  plan.shell_binning = on_shell_grid(binning, plan.shell_n);
  plan.shell_layout = plan.reduced ? make_slab_layout(plan.shell_n, comm) : plan.layout;
  const double reach = binning.hi(binning.n_bispec - 1);
  std::ostringstream msg;
  msg << "shell grid " << plan.shell_n << "^3";
  if (plan.reduced)
    msg << ": the smallest FFT-friendly size above 3 kmax/k_f = " << short_number(3 * reach, 6)
        << " (shell fields, triangle counts and sums; P(k) on the " << plan.ngrid << "^3 mesh)";
  else
    msg << ": the mesh ("
        << (params.shell_grid == ShellGridChoice::Full
                ? std::string("--shell-grid full")
                : "no --kmax below N k_f/3, or no smaller FFT-friendly size above 3 kmax/k_f = " +
                      short_number(3 * reach, 6))
        << ")";
  log.info(msg.str());
}

// The triangles and the geometry cache. Rank 0's cache folder (from the option or its environment)
// and rank 0's look into it hold for every rank: whether the counts are cached changes the
// shell-group plan, and ranks with different plans meet in mismatched all-to-alls (node-local
// caches, array jobs racing on a shared one).
void plan_cache(MeasurePlan& plan, const MeasureParams& params, const Log& log, MPI_Comm comm) {
  plan.triangles = make_triangles(plan.binning, params.open_triangles);
  const std::string cache_dir = root_decides<std::string>(comm, [&] { return resolve_cache_dir(params.cache_dir); });
  plan.planning.wisdom_dir = cache_dir;  // measured FFTW plans kept beside the triangle counts
  plan.planning.quiet = params.quiet;
  plan.planning.threads = omp_get_max_threads();  // as start_run set them
  plan.cache_file = cache_dir.empty() ? "" : geometry_cache_file(cache_dir, plan.shell_binning, plan.triangles);
  // Read before the memory plan, so that a damaged cache file (recomputed) is planned for as no cache.
  if (!plan.cache_file.empty())
    plan.cached = load_geometry(plan.cache_file, plan.shell_binning, plan.triangles, log, comm);
}

// The log line of a stage in shell groups: the cost of groups is the shell FFTs redone for every
// pass that does not hold them yet. The counts build 3 fields per shell, then 2 (one of them kept
// from the first stage without groups).
void log_shell_groups(const MeasurePlan& plan, double budget_gb, const char* stage, int size, double bytes,
                      bool counts, const Log& log) {
  const int n_bispec = plan.binning.n_bispec;
  const auto passes = group_passes(plan.triangles, n_bispec, size);
  const std::size_t ffts =
      counts ? shell_builds(passes, 3) + shell_builds(passes, 2) : shell_builds(passes, plan.n_fields);
  log.info(std::string("memory budget ") + gigabytes(budget_gb * 1e9) + ": " + stage + " in shell groups of " +
           std::to_string(size) + " (" + std::to_string(passes.size()) + " passes, " + std::to_string(ffts) +
           " shell FFTs instead of " + std::to_string((counts ? 4 : plan.n_fields) * n_bispec) + "), " +
           gigabytes(bytes) + " per rank");
}

// The predicted peak per rank (the largest slab and share, or one chunk of a streamed snapshot),
// before the large allocations, and from it the chunks and shell groups of --memory-budget.
void plan_memory(MeasurePlan& plan, const std::vector<MeasureSource>& sources, const MeasureParams& params,
                 const Log& log, MPI_Comm comm) {
  std::size_t mine = 0;
  bool with_masses = false, interlace = false, all_float = true;
  unsigned long long largest_share = 0;
  for (const MeasureSource& s : sources) {
    if (s.is_mesh) continue;
    mine += s.stream ? 0 : s.particles.particles.size();
    with_masses = with_masses || (s.stream ? s.stream->per_particle_mass() : !s.particles.particles.mass.empty());
    interlace = interlace || s.params.interlace;
    if (s.stream) {
      largest_share = std::max<unsigned long long>(largest_share, s.stream->local_count());
      all_float = all_float && s.stream->float_positions();
    }
  }
  unsigned long long most_particles = mine;
  MPI_Allreduce(MPI_IN_PLACE, &most_particles, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
  MPI_Allreduce(MPI_IN_PLACE, &largest_share, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
  const SlabLayout widest = widest_slab(plan.layout, comm);
  const SlabLayout widest_shell = plan.reduced ? widest_slab(plan.shell_layout, comm) : widest;
  // Streamed particles are positions of the file's precision; particles read whole are doubles.
  const int position_bytes = most_particles == 0 && all_float ? 4 : 8;
  const double budget = params.memory_budget_gb * 1e9;
  if (largest_share > 0) {
    plan.chunk_particles = choose_chunk_particles(
        static_cast<std::uint64_t>(params.chunk_particles), budget,
        assignment_mesh_bytes(widest, interlace, plan.n_fields) +
            exchange_bytes(static_cast<std::size_t>(most_particles), with_masses),
        particle_bytes(1, with_masses, position_bytes), largest_share);
    most_particles += plan.chunk_particles;
  }
  // No bispectrum shells: the shell stages hold nothing (memory_estimate.hpp).
  const int n_bispec = plan.bispectrum ? plan.binning.n_bispec : 0;
  const MemoryEstimate memory = estimate_memory(widest, n_bispec, static_cast<std::size_t>(most_particles),
                                                with_masses, interlace, params.precision, plan.cached.has_value(),
                                                plan.n_fields, position_bytes, &widest_shell);
  const std::string chunks =
      largest_share == 0 ? std::string()
                         : " with particles in " +
                               std::to_string((largest_share + plan.chunk_particles - 1) / plan.chunk_particles) +
                               " chunk(s) of up to " + std::to_string(plan.chunk_particles);
  const std::string shell_stages =
      !plan.bispectrum ? std::string(", power only")
                       : ", triangle counts " + (plan.cached ? std::string("cached") : gigabytes(memory.triangle_counts)) +
                             ", bispectrum " + gigabytes(memory.bispectrum);
  log.info("memory estimate per rank: " + gigabytes(memory.peak()) + " (assignment " + gigabytes(memory.assignment) +
           chunks + shell_stages + ")");
  plan.groups = plan_shell_groups(widest_shell, n_bispec, params.precision, memory, budget, plan.n_fields);
  const ShellGroupPlan& groups = plan.groups;
  if (groups.counts > 0)
    log_shell_groups(plan, params.memory_budget_gb, "triangle counts", groups.counts, groups.counts_bytes, true, log);
  if (groups.bispectrum > 0)
    log_shell_groups(plan, params.memory_budget_gb, "bispectrum", groups.bispectrum, groups.bispectrum_bytes, false,
                     log);
}

}  // namespace

MeasurePlan plan_measurement(const std::vector<MeasureSource>& sources, const MeasureParams& params, const Log& log,
                             MPI_Comm comm) {
  MeasurePlan plan;
  plan.ngrid = sources.front().ngrid;
  plan.box = sources.front().box;
  plan.n_inputs = sources.size();
  plan.n_fields = 0;
  for (const MeasureSource& s : sources) plan.n_fields = std::max(plan.n_fields, s.field + 1);
  plan.bispectrum = params.bispectrum;
  if (plan.bispectrum)
    plan.combinations = plan.several() ? params.combinations_measured() : std::vector<std::string>{"AAA"};
  plan.multipoles = params.multipoles;
  plan.los_axis = params.los_axis();
  plan.precision = params.precision;
  plan_grids(plan, params, log, comm);
  if (plan.bispectrum) plan_cache(plan, params, log, comm);
  plan_memory(plan, sources, params, log, comm);
  return plan;
}

}  // namespace bispec
