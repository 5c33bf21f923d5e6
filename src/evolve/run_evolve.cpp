#include "bispec/evolve/run_evolve.hpp"

#include <cmath>
#include <sstream>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/core/log.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/evolve/pm_evolution.hpp"
#include "bispec/io/input_format.hpp"
#include "bispec/io/particle_reader.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

// ρ_crit = 27.7536627 × 1e10 Msun/h per (Mpc/h)³, Gadget's mass unit (as `bispec ics` writes it).
constexpr double kCriticalDensity = 27.7536627;

// The cosmology of the run: the ICs' header where it has one (docs/conventions.md: Evolution), the
// flags and their defaults otherwise. Only flat ΛCDM is integrated.
CosmologyParams run_cosmology(const SnapshotInfo& info, CosmologyParams flags) {
  if (info.omega0) flags.omega_m = *info.omega0;
  if (info.hubble_param && *info.hubble_param > 0) flags.h = *info.hubble_param;
  if (info.omega_lambda && std::abs(*info.omega_lambda + flags.omega_m - 1) > 1e-6)
    throw Error(info.path,
                "Header Omega0 + OmegaLambda = " + short_number(flags.omega_m + *info.omega_lambda, 8) +
                    ": only a flat universe can be evolved");
  return flags;
}

// NP with NP^3 = n, or 0.
int cube_root(std::uint64_t n) {
  auto r = static_cast<std::uint64_t>(std::llround(std::cbrt(static_cast<double>(n))));
  return r * r * r == n ? static_cast<int>(r) : 0;
}

}  // namespace

std::string pm_provenance(int steps, double z_start, int pm_grid) {
  return "PM N-body, " + std::to_string(steps) + " steps from z=" + short_number(z_start, 6) + ", PM grid " +
         std::to_string(pm_grid) + "^3";
}

GadgetHdf5WriteSpec evolved_snapshot_spec(const SnapshotInfo& ics, const CosmologyParams& cosmology, double z,
                                          int nfiles, int steps, int pm_grid) {
  GadgetHdf5WriteSpec spec;
  spec.box = ics.box;
  spec.redshift = z;
  spec.nfiles = nfiles;
  spec.fnl = ics.fnl;
  spec.seed = ics.seed;
  spec.lattice_ics = false;
  spec.lattice_evolved = ics.lattice_ics || ics.lattice_evolved;
  spec.particle_mass =
      kCriticalDensity * cosmology.omega_m * std::pow(ics.box, 3) / static_cast<double>(ics.n_total);
  spec.omega0 = cosmology.omega_m;
  spec.omega_lambda = cosmology.omega_lambda();
  spec.omega_baryon = cosmology.omega_b;
  spec.hubble_param = cosmology.h;
  spec.extra_numbers = {
      {"BispecRedshiftStart", ics.redshift}, {"BispecSteps", steps}, {"BispecPmGrid", pm_grid}};
  spec.extra_strings = {{"BispecFieldsMadeBy", pm_provenance(steps, ics.redshift, pm_grid)},
                        {"BispecVersion", version_string}};
  return spec;
}

void run_evolve(const EvolveParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const double t_start = MPI_Wtime();
  const int threads = resolve_threads(params.threads, comm);
  set_threads(threads);
  // Decided on rank 0 alone (the file system may look different from other nodes).
  collective_try(comm, [&] {
    if (rank == 0) params.check_outputs();
  });

  InputFormat format = params.format;
  if (format == InputFormat::Auto) collective_try(comm, [&] { format = detect_format(params.input); });
  if (format == InputFormat::MeshHdf5) throw Error(params.input, "is a mesh, not particles with velocities");
  StageTimer read_timer(log, comm, "read");
  ParticleReadOptions options;
  options.length_unit = params.length_unit;
  options.ptypes = params.ptypes;
  options.velocities = true;
  ParticleInput input = read_particles(format, params.input, options, comm);
  const SnapshotInfo& info = input.info;
  read_timer.done(std::to_string(info.n_total) + " particles at z = " + short_number(info.redshift, 6) +
                  ", box " + short_number(info.box, 6) + " Mpc/h");
  if (!input.particles.mass.empty())
    throw Error(params.input, "holds particles of different masses; the PM solver evolves equal masses only");
  for (const double z : params.redshifts)
    if (!(z < info.redshift))
      throw Error(params.input, "is at z = " + short_number(info.redshift, 6) +
                                    "; cannot evolve to z = " + redshift_label(z) +
                                    " (every --redshifts value must be below the file's)");

  CosmologyParams cosmology;
  collective_try(comm, [&] { cosmology = run_cosmology(info, params.cosmology); });
  int pm_grid = params.pm_grid;
  if (pm_grid == 0) {
    const int lattice = cube_root(info.n_total);
    if (lattice == 0)
      throw Error("--pm-grid",
                  "is required: " + std::to_string(info.n_total) + " particles are not a cubic lattice");
    pm_grid = 2 * lattice;
  }
  {
    std::ostringstream banner;
    banner << "bispec " << version_string << " evolve: " << n_ranks << " rank(s), " << threads
           << " thread(s) each; " << pm_provenance(params.steps, info.redshift, pm_grid) << ", Omega_m "
           << cosmology.omega_m << (info.omega0 ? " (from the header)" : " (--omega-m)");
    log.info(banner.str());
  }

  PmRun run;
  run.box = info.box;
  run.z_start = info.redshift;
  run.z_out = params.redshifts;
  run.steps = params.steps;
  run.pm_grid = pm_grid;
  run.cosmology = cosmology;
  run.memory_budget_gb = params.memory_budget_gb;
  evolve_particles(input.particles, run, log, comm,
                   [&](double z, const ParticleSet& particles, const std::vector<float>& u) {
                     StageTimer write_timer(log, comm, "write z=" + redshift_label(z));
                     unsigned long long mine = particles.size(), first = 0;
                     MPI_Exscan(&mine, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
                     if (rank == 0) first = 0;
                     const std::vector<std::string> files = write_gadget_hdf5_parallel(
                         params.snapshot_stem(z),
                         evolved_snapshot_spec(info, cosmology, z, params.nfiles, params.steps, pm_grid),
                         particles.pos, u, first, comm, particles.id);
                     write_timer.done(files.front() + (files.size() > 1 ? " ..." : ""));
                   });
  double peak = peak_memory_bytes(), peak_max = 0;
  MPI_Reduce(&peak, &peak_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
  std::ostringstream done;
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GB", peak_max / 1e9);
  done << "done in " << short_number(MPI_Wtime() - t_start, 4) << " s; peak memory per rank " << text;
  log.info(done.str());
}

}  // namespace bispec
