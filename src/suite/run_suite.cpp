#include "bispec/suite/run_suite.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bispec/combine/run_combine.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/log.hpp"
#include "bispec/core/format.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/evolve/pm_evolution.hpp"
#include "bispec/evolve/run_evolve.hpp"
#include "bispec/fisher/run_fisher.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/measurement_writer.hpp"
#include "bispec/ics/lpt.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/suite/plot_command.hpp"
#include "bispec/theory/run_theory.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

namespace fs = std::filesystem;

std::string seconds(double s) {
  char text[32];
  if (s < 100)
    std::snprintf(text, sizeof text, "%.1f s", s);
  else
    std::snprintf(text, sizeof text, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void write_text_atomically(const std::string& path, const std::string& text) {
  TemporaryOutput output(path);
  {
    std::ofstream out(output.path());
    out << text;
    if (!out) throw Error(path, "cannot be written");
  }
  output.commit();
}

// Root only: the folders, README.txt, and suite.ini — which must match a suite already in the folder,
// so that a rerun resumes the same suite and never mixes two. Only `realizations` may change: more
// add members (seeds first-seed + r - 1 go on), fewer leave the others' files alone; suite.ini then
// says the new number. Returns a note for the log when it changed.
std::string prepare_results_tree(const SuiteParams& params) {
  const std::string settings = params.settings_ini();
  const std::string ini = params.output_dir + "/suite.ini";
  std::string note;
  const bool exists = fs::exists(ini);
  if (exists) {
    const std::string previous = read_text(ini);
    // suite.ini files of earlier versions lack the phases line (SuiteParams::settings_ini).
    if (previous.find("\n# phases:") == std::string::npos)
      throw Error(ini, "was written by an earlier version of bispec, whose members have other phases for every "
                       "seed (docs/conventions.md: Initial conditions, Phases); use another --output-dir or "
                       "remove the folder");
    const std::vector<std::string> differ = differing_settings(previous, settings);
    if (!differ.empty()) {
      std::string list;
      for (const std::string& d : differ) list += (list.empty() ? "" : "; ") + d;
      throw Error(ini, "holds a different suite: " + list +
                           "; use another --output-dir or remove the folder (only realizations may change)");
    }
    const std::string before = setting_value(previous, "realizations");
    if (before != std::to_string(params.realizations))
      note = "realizations " + before + " -> " + std::to_string(params.realizations) + " in " + ini +
             ": finished members are kept, missing ones measured";
  }
  std::error_code ec;
  for (const char* sub : {"members", "combined", "cache"}) {
    fs::create_directories(params.output_dir + "/" + sub, ec);
    if (ec) throw Error(params.output_dir + "/" + sub, "cannot be created: " + ec.message());
  }
  if (!exists || !note.empty()) write_text_atomically(ini, settings);
  write_text_atomically(params.output_dir + "/README.txt", results_tree_readme(params));
  return note;
}

// Root decides, every rank learns: is this member's measurement at z finished (a readable file)?
bool finished(const std::string& file) {
  if (!h5::file_exists(file)) return false;
  try {
    (void)read_measurement_hdf5(file);
    return true;
  } catch (const Error&) {
    return false;  // damaged (e.g. a disk error): measured again
  }
}

// Which of a member's files are finished: at(k, zi) for measurement kind k (SuiteParams::measurements)
// at redshift index zi.
struct Finished {
  std::size_t n_redshifts = 0;
  std::vector<char> flags;  // kind-major
  bool at(std::size_t k, std::size_t zi) const { return flags[k * n_redshifts + zi] != 0; }
  // Every kind finished at zi: nothing to measure there.
  bool all_at(std::size_t zi) const {
    for (std::size_t k = 0; k < flags.size() / n_redshifts; ++k)
      if (!at(k, zi)) return false;
    return true;
  }
};

Finished finished_flags(const SuiteParams& params, const SuiteMember& m, MPI_Comm comm) {
  const std::vector<SuiteMeasurement> kinds = params.measurements();
  Finished done{params.redshifts.size(), std::vector<char>(kinds.size() * params.redshifts.size(), 0)};
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    for (std::size_t k = 0; k < kinds.size(); ++k)
      for (std::size_t zi = 0; zi < done.n_redshifts; ++zi)
        done.flags[k * done.n_redshifts + zi] =
            finished(params.measurement_file(m, params.redshifts[zi], kinds[k]));
  MPI_Bcast(done.flags.data(), static_cast<int>(done.flags.size()), MPI_CHAR, 0, comm);
  return done;
}

IcsParams ics_params_of(const SuiteParams& params, const SuiteMember& m) {
  IcsParams ics;
  ics.particles = params.particles;
  ics.box = params.box;
  ics.seed = m.seed;
  ics.fnl = m.fnl;
  ics.fnl_template = params.fnl_template;
  ics.redshift_initial = params.redshift_initial;
  ics.lpt = params.lpt;
  ics.transfer = params.transfer;
  ics.cosmology = params.cosmology;
  return ics;
}

// How the suite's fields are made, as measurement attributes (docs/conventions.md: Evolution).
FieldProvenance suite_provenance(const SuiteParams& params) {
  FieldProvenance p;
  p.made_by = params.fields_made_by();
  p.numbers = {{"particles", params.particles}, {"box", params.box}};
  if (params.evolves()) {
    p.numbers.push_back({"pm_steps", params.steps});
    p.numbers.push_back({"pm_grid", params.resolved_pm_grid()});
    p.numbers.push_back({"redshift_start", params.redshift_initial});
  } else {
    p.numbers.push_back({"lpt", params.lpt});
  }
  return p;
}

// Where a member's time went (rank 0's wall seconds), for its log line.
struct MemberWork {
  int measured = 0;    // redshifts measured
  double ics = 0;      // the LPT fields and the displaced lattice
  double evolve = 0;   // the PM run, measurements and snapshots left out
  double measure = 0;  // measurements (and snapshots written)
};

// Measures the member at every unfinished redshift, each kind of measurement not finished there.
MemberWork run_member(const SuiteParams& params, const SuiteMember& m, const Finished& done,
                      const LinearPower& power, MPI_Comm comm) {
  MemberWork work;
  double t = MPI_Wtime();
  const auto lap = [&t](double& into) {
    const double now = MPI_Wtime();
    into += now - t;
    t = now;
  };
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  collective_try(comm, [&] {
    if (rank != 0) return;
    std::error_code ec;
    fs::create_directories(params.member_dir(m), ec);
    if (ec) throw Error(params.member_dir(m), "cannot be created: " + ec.message());
  });
  MemberField field = make_member_field(params.particles, params.box, static_cast<std::uint64_t>(m.seed),
                                        m.fnl, params.fnl_template, params.lpt, power, comm);
  const FieldProvenance provenance = suite_provenance(params);
  const std::vector<SuiteMeasurement> kinds = params.measurements();
  // Every kind not finished at zi, from this rank's positions and velocities (Gadget's u) of the
  // member at that redshift: the particles are made once and measured in real space and, moved by
  // their velocities, in redshift space (docs/conventions.md: Realization suites).
  const auto measure_at = [&](std::size_t zi, std::vector<double> pos, const std::vector<float>& u,
                              std::uint64_t n_total) {
    const double z = params.redshifts[zi];
    std::size_t last = kinds.size();
    while (last > 0 && done.at(last - 1, zi)) --last;
    for (std::size_t k = 0; k < last; ++k) {
      if (done.at(k, zi)) continue;
      // The last one measured takes the positions, the others a copy.
      std::vector<double> mine;
      if (k + 1 == last)
        mine = std::move(pos);
      else
        mine = pos;
      ParticleInput input = lattice_input(std::move(mine), n_total, params.box, z, m.fnl, params.fnl_template,
                                          m.seed, params.member_dir(m));
      input.info.lattice_ics = !params.evolves();
      input.info.lattice_evolved = params.evolves();  // docs/conventions.md: Evolution (shot noise)
      input.info.provenance = provenance;
      if (kinds[k].redshift_space()) {
        input.particles.vel.assign(u.begin(), u.end());
        input.info.has_velocities = true;
        input.info.omega0 = params.cosmology.omega_m;  // H(a) of the suite's cosmology
      }
      measure_particles(std::move(input), params.measure_params(m, zi, kinds[k]), comm);
    }
  };
  if (!params.evolves()) {
    for (std::size_t zi = 0; zi < params.redshifts.size(); ++zi) {
      if (done.all_at(zi)) continue;
      const double z = params.redshifts[zi];
      if (params.mesh_out)
        write_linear_mesh(field, params.box, power, z, m.fnl, m.seed, params.linear_mesh_file(m, z), true, comm);
      LatticeParticles particles =
          displace_lattice(field.displacement, params.box, lpt_growth(params.cosmology, z, 0.0));
      lap(work.ics);
      if (params.keep_snapshots) {
        IcsParams ics = ics_params_of(params, m);
        ics.redshift = z;
        write_gadget_hdf5_parallel(params.snapshot_stem(m, z), snapshot_spec(ics, z, power.sigma8(0.0)),
                                   particles.pos, particles.vel, particles.first, comm);
      }
      measure_at(zi, std::move(particles.pos), particles.vel, particles.n_total);
      lap(work.measure);
      ++work.measured;
    }
    return work;
  }

  // evolve = pm: 2LPT ICs at redshift_initial, evolved through every redshift of the suite (the same
  // steps whatever was finished before, so a resumed member gets the same particles), measured where
  // not finished yet.
  for (std::size_t zi = 0; zi < params.redshifts.size(); ++zi)
    if (!done.all_at(zi) && params.mesh_out)
      write_linear_mesh(field, params.box, power, params.redshifts[zi], m.fnl, m.seed,
                        params.linear_mesh_file(m, params.redshifts[zi]), true, comm);
  LatticeParticles lattice =
      displace_lattice(field.displacement, params.box, lpt_growth(params.cosmology, params.redshift_initial, 0.0));
  field = MemberField();  // the LPT fields are not needed any more
  const std::uint64_t n_total = lattice.n_total;
  ParticleSet particles;
  particles.pos = std::move(lattice.pos);
  particles.vel.assign(lattice.vel.begin(), lattice.vel.end());
  particles.id.resize(particles.size());
  for (std::size_t i = 0; i < particles.id.size(); ++i) particles.id[i] = lattice.first + i + 1;
  lattice = LatticeParticles();
  lap(work.ics);

  PmRun run;
  run.box = params.box;
  run.z_start = params.redshift_initial;
  run.z_out = params.redshifts;
  run.steps = params.steps;
  run.spacing = params.step_spacing;
  run.pm_grid = params.resolved_pm_grid();
  run.cosmology = params.cosmology;
  run.progress = false;
  SnapshotInfo ics;
  ics.box = params.box;
  ics.redshift = params.redshift_initial;
  ics.n_total = n_total;
  ics.fnl = m.fnl;
  ics.fnl_template = params.fnl_template;
  ics.seed = m.seed;
  ics.lattice_ics = true;
  const Log quiet(comm, true);
  evolve_particles(particles, run, quiet, comm, [&](double z, const ParticleSet& evolved, const std::vector<float>& u) {
    std::size_t zi = 0;
    while (params.redshifts[zi] != z) ++zi;
    lap(work.evolve);
    if (done.all_at(zi)) return;
    if (params.keep_snapshots) {
      unsigned long long mine = evolved.size(), first = 0;
      MPI_Exscan(&mine, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      if (rank == 0) first = 0;
      write_gadget_hdf5_parallel(params.snapshot_stem(m, z),
                                 evolved_snapshot_spec(ics, params.cosmology, z, 1, run.steps, run.spacing, run.pm_grid),
                                 evolved.pos, u, first, comm, evolved.id);
    }
    measure_at(zi, evolved.pos, u, n_total);
    lap(work.measure);
    ++work.measured;
  });
  return work;
}

// The theory tables beside one combined file (its stem STEM: STEM.theory.txt, STEM.power_theory.txt).
// Real space: tree level (and the one loop) at the effective triangles, B0 averaged over the bins, and
// the one-loop P with the suite's fNL; redshift space: the tree-level multipoles B{ell}_{j} at the effective triangles and
// Kaiser's P_ell, both for Gaussian initial conditions, the members the figures compare with them
// (docs/conventions.md: Realization suites).
void write_theory_tables(const SuiteParams& params, double z, const SuiteMeasurement& kind,
                         OneLoopIntegralCache& loop_cache, const Log& log, MPI_Comm comm) {
  // Rank 0's checks (its output folder) hold for every rank.
  const auto validated = [comm, &log](const TheoryParams& theory) {
    collective_try(comm, [&] {
      if (log.is_root()) theory.validate();
    });
    return theory;
  };
  const std::string stem = params.combined_stem(z, kind);
  TheoryParams theory;
  theory.action = TheoryAction::bispectrum;
  theory.from = params.combined_file(z, kind);
  theory.cosmology = params.cosmology;
  theory.transfer = params.transfer;
  // The IR cutoff of B112II defaults to the box's k_f. The one-loop bispectrum exists for local fNL
  // only (docs/conventions.md: Theory); B0 of the other templates comes from the combined file's
  // fnl_template.
  theory.one_loop =
      params.one_loop && !kind.redshift_space() && params.fnl_template == PrimordialTemplate::local;
  theory.rsd = kind.redshift_space();
  if (kind.redshift_space()) theory.fnl = 0.0;  // f(z) from the cosmology at the file's redshift
  // B0 averaged over the bins too, for the figures' difference rows (docs/conventions.md: Theory).
  theory.bin_average = !kind.redshift_space() && params.fnl != 0;
  theory.output = stem + ".theory.txt";
  theory.overwrite = true;
  theory.quiet = params.quiet;
  // The redshifts share their effective triangles: the one loop is integrated at the first and
  // scaled by the growth factor at the others (theory/run_theory.hpp).
  run_theory(validated(theory), comm, &loop_cache);

  // P from k_f to k_Ny for the power figure: one loop with the suite's fNL (P12), or Kaiser's.
  TheoryParams power = theory;
  power.action = TheoryAction::power;
  power.from.clear();
  power.kir.reset();
  power.z = z;
  power.fnl = kind.redshift_space() ? 0.0 : params.fnl;
  power.primordial = params.fnl_template;  // P12 exists for every template
  power.primordial_given = true;
  power.one_loop = !kind.redshift_space();
  power.kmin = 2 * M_PI / params.box;
  power.kmax = M_PI * params.ngrid / params.box;
  power.nk = 60;
  power.output = stem + ".power_theory.txt";
  run_theory(validated(power), comm);
}

void combine_all(const SuiteParams& params, const Log& log, MPI_Comm comm) {
  // Every member, kind and redshift is checked before any combined file is written.
  const std::vector<SuiteMember> members = params.members();
  const std::vector<SuiteMeasurement> kinds = params.measurements();
  std::vector<Finished> done;
  for (const SuiteMember& m : members) done.push_back(finished_flags(params, m, comm));
  for (std::size_t k = 0; k < kinds.size(); ++k)
    for (std::size_t zi = 0; zi < params.redshifts.size(); ++zi) {
      std::vector<std::string> missing;
      for (std::size_t i = 0; i < members.size(); ++i)
        if (!done[i].at(k, zi)) missing.push_back(members[i].name);
      if (missing.empty()) continue;
      std::string list;
      for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
      if (missing.size() > 5) list += ", ...";
      const double z = params.redshifts[zi];
      throw Error(params.combined_file(z, kinds[k]),
                  "cannot be made: " + std::to_string(missing.size()) + " member(s) not measured at z = " +
                      redshift_label(z) + (kinds[k].redshift_space() ? " in redshift space" : "") + " (" +
                      list + "); run them first (bispec suite --member-index I)");
    }
  OneLoopIntegralCache loop_cache;
  for (const double z : params.redshifts)
    for (const SuiteMeasurement& kind : kinds) {
      StageTimer timer(
          log, comm,
          "combine z=" + redshift_label(z) + (kind.redshift_space() ? " redshift space " + kind.rsd : ""));
      CombineParams combine;
      for (const SuiteMember& m : members) combine.inputs.push_back(params.measurement_file(m, z, kind));
      combine.output = params.combined_file(z, kind);
      combine.overwrite = true;  // the combination of finished members is always made anew
      combine.quiet = true;
      run_combine(combine, comm);
      write_theory_tables(params, z, kind, loop_cache, log, comm);
      timer.done(combine.output + ", theory tables");
    }
}

// σ(fNL) forecasts beside the combined files (docs/fisher.md), one per redshift, with the Gaussian
// covariance: a suite of a few realizations cannot support a sample covariance of its hundreds of
// points. Needs the −f members (the derivative is a central difference).
void forecast_all(const SuiteParams& params, const Log& log, MPI_Comm comm) {
  if (!params.minus_fnl) {
    log.info("no fNL forecast: it needs the -fNL members (the suite has minus-fnl = no)");
    return;
  }
  for (const double z : params.redshifts) {
    StageTimer timer(log, comm, "fisher z=" + redshift_label(z));
    FisherParams fisher;
    for (const SuiteMember& m : params.members()) fisher.inputs.push_back(params.measurement_file(m, z));
    fisher.output = params.fisher_stem(z);
    fisher.covariance = CovarianceKind::gaussian;
    fisher.overwrite = true;  // made anew from the finished members, as the combined files are
    fisher.quiet = true;
    const std::vector<FisherResult> results = run_fisher(fisher, comm);
    std::string detail = fisher.output + ".txt, .h5";
    if (!results.empty()) {
      const ForecastStep& last = results.front().forecast.steps.back();
      detail += "; sigma(fNL) at kmax = " + short_number(last.kmax, 4) + " h/Mpc: P " + short_number(last.sigma[0], 4) +
                ", B " + short_number(last.sigma[1], 4) + ", P+B " + short_number(last.sigma[2], 4) + " (gaussian covariance)";
    }
    timer.done(detail);
  }
}

}  // namespace

namespace {

// What the members' measurements do about shot noise, and why (docs/conventions.md: Estimators and
// Evolution): the members start as displaced lattices, evolved by the PM solver or not.
std::string suite_shot_noise(const SuiteParams& params) {
  return std::string("shot noise: none subtracted (shot_noise_mode = none): the members are displaced lattices") +
         (params.evolves() ? " evolved by\n"
                             "                             the PM solver (evolve = pm), whose discreteness noise "
                             "stays below Poisson\n"
                             "                             on the scales the mesh resolves (docs/conventions.md: "
                             "Evolution)"
                           : " (evolve = none,\n"
                             "                             no N-body), whose discreteness noise is far below "
                             "Poisson\n"
                             "                             (docs/conventions.md: Estimators)");
}

}  // namespace

std::string results_tree_readme(const SuiteParams& params) {
  std::ostringstream out;
  out << "Results of `bispec suite` (bispec " << version_string
      << "; docs/conventions.md: Realization suites).\n"
      << "Fields: " << params.fields_made_by() << " (suite keys evolve, steps, pm-grid, redshift-initial;\n"
      << "docs/conventions.md: Evolution). Every member and combined file says the same in its root\n"
      << "attribute fields_made_by, with the numbers in fields_particles, fields_box, fields_pm_steps, ...\n"
      << "Seeds: each realization's Gaussian modes are drawn one per Fourier mode from its seed\n"
      << "(docs/conventions.md: Initial conditions, Phases), the same at any particle count. This changed\n"
      << "every seed's field relative to earlier versions of bispec, which drew it cell by cell: members\n"
      << "made by those are other realizations and must not be combined with these.\n"
      << "Primordial non-Gaussianity: the " << to_string(params.fnl_template)
      << " template (suite key template;\ndocs/conventions.md: Initial conditions), fNL = 0, +"
      << exact_number(params.fnl) << (params.minus_fnl ? ", -" + exact_number(params.fnl) : std::string())
      << "; every fNL file says so in its attribute fnl_template."
      << (params.fnl_template == PrimordialTemplate::local
              ? "\n\n"
              : "\nThe one-loop bispectrum exists for local fNL only, so the theory tables hold the tree "
                "level\n"
                "(B0 of this template, B112, SC01); the one-loop P12 is this template's.\n\n")
      << "suite.ini                    the settings of this suite; a rerun into this folder must match them\n"
      << "                             (finished members are skipped, so a killed job resumes)\n"
      << "cache/                       triangle counts and effective triangles, computed once per "
         "grid/binning\n"
      << "members/rR_fnlF/zZ.h5        `bispec measure` result (docs/conventions.md: Output file) of "
         "realization R (seed first-seed+R-1)\n"
      << "                             at fNL = F and redshift Z; attributes fnl and seed say the same;\n"
      << "                             " << suite_shot_noise(params) << "\n";
  if (params.keep_snapshots)
    out << "members/rR_fnlF/snapshot_zZ.hdf5  the member's particles at Z (Gadget-4 HDF5 layout, Mpc/h)\n";
  if (params.mesh_out) out << "members/rR_fnlF/linear_zZ.h5 the member's linear delta_L(x, Z) on the particle grid\n";
  out << "combined/zZ.h5               members combined (`bispec combine`, docs/conventions.md: Realization "
         "suites): means and errors on the\n"
      << "                             mean of B_G, B_NG, Q_G, ratio, diff, even, and the same for P\n"
      << "combined/zZ.<set>.txt        the shape sets: equilateral, isosceles, squeezed, generic1, generic2\n"
      << "combined/zZ.theory.txt       `bispec theory bispectrum --from combined/zZ.h5"
      << (params.one_loop && params.fnl_template == PrimordialTemplate::local ? " --one-loop" : "")
      << (params.fnl != 0 ? " --bin-average" : "") << "`: B0, B112,\n"
      << "                             B_tree, SC01 (and the nine one-loop terms) at each row's effective "
         "triangle"
      << (params.fnl != 0 ? ",\n                             and B0_bin, B112_bin, B_tree_bin, averaged over the row's bins"
                          : "")
      << "\n"
      << "combined/zZ.power_theory.txt `bispec theory power --one-loop --fnl F --template "
      << to_string(params.fnl_template) << "`: P_lin, P22, P13, P12, P_1loop\n"
      << "combined/zZ.fisher.txt       `bispec fisher --covariance gaussian`: sigma(fNL, "
      << to_string(params.fnl_template) << ") of P, B and P+B against kmax\n"
      << "combined/zZ.fisher.h5        its derivatives dP/dfNL, dB/dfNL, covariances and scan "
         "(docs/fisher.md)\n"
      << "plots/                       figures from `" << plot_command(params.output_dir) << "`\n";
  if (params.rsd != "none") {
    const std::string s = params.measurements().back().suffix;  // ".rsd_x" or ".rsd_all"
    out << "\nRedshift space (suite key rsd = " << params.rsd << "; docs/redshift-space.md):\n"
        << "members/rR_fnlF/zZ" << s << ".h5   the same particles moved by v/(aH) along "
        << (params.rsd == "all" ? "x, y and z in turn (their mean; each axis in the groups *_los_x, ...)"
                                : "x")
        << ",\n                             measured with --multipoles 0,2: P0 P2 in power, B0_1 B2_1 B2_2 "
           "B2_3 in bispectrum\n"
        << "combined/zZ" << s
        << ".h5        those members combined: X_G_mean X_G_err ... for each multipole X\n"
        << "combined/zZ" << s << ".<set>.txt the shape sets of the redshift-space multipoles\n"
        << "combined/zZ" << s << ".theory.txt  `bispec theory bispectrum --rsd --fnl 0 --from combined/zZ"
        << s
        << ".h5`:\n                             tree-level B0_1 B2_j (and B4_j, B6_j) at the effective triangles, "
           "for the G members\n"
        << "combined/zZ" << s
        << ".power_theory.txt  `bispec theory power --rsd`: Kaiser's P0 P2 P4 (P6 = 0) of P_lin\n"
        << "plots/redshift_space.png     P0, P2 and the equilateral B0, B2 of the G members against that "
           "theory\n";
  }
  return out.str();
}

void run_suite(const SuiteParams& params, MPI_Comm comm) {
  const Log log(comm, params.quiet);
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const std::vector<SuiteMember> all = params.members();
  if (params.list_members) {
    if (rank == 0) {
      std::printf("# index realization seed fnl folder\n");
      for (const SuiteMember& m : all)
        std::printf("%d %d %lld %g %s\n", m.index, m.realization, m.seed, m.fnl, m.name.c_str());
      std::printf("members: %zu\n", all.size());
      std::fflush(stdout);
    }
    return;
  }
  const double t_start = MPI_Wtime();
  std::string tree_note;  // rank 0's
  const int threads = resolve_threads(params.threads, comm);
  const ScopedThreads scoped_threads(threads);
  warn_if_oversubscribed(threads, log, comm);
  collective_try(comm, [&] {
    if (rank != 0) return;
    const std::string ini = params.output_dir + "/suite.ini";
    if (params.combine_only && !fs::exists(ini))
      throw Error(ini, "not found: --combine-only needs a suite started in --output-dir " + params.output_dir);
    tree_note = prepare_results_tree(params);
  });
  if (!tree_note.empty()) log.info(tree_note);
  const std::vector<SuiteMember> selected = params.selected_members();
  {
    std::ostringstream banner;
    banner << "bispec " << version_string << " suite: " << params.realizations << " realization(s) x fNL 0, "
           << params.fnl;
    if (params.minus_fnl) banner << ", " << -params.fnl;
    if (params.fnl_template != PrimordialTemplate::local)
      banner << " (" << to_string(params.fnl_template) << ")";
    banner << " x " << params.redshifts.size() << " redshift(s); " << params.particles << "^3 particles in "
           << params.box << " Mpc/h, " << params.ngrid << "^3 mesh; fields: " << params.fields_made_by()
           << (params.rsd == "none"
                   ? ""
                   : "; also in redshift space along " + std::string(params.rsd == "all" ? "x, y, z" : "x"))
           << "; " << n_ranks << " rank(s); results in " << params.output_dir;
    log.info(banner.str());
    log.info("members measured with no shot noise subtracted: displaced lattices, far less noisy than Poisson "
             "(docs/conventions.md: Estimators)");
    if (selected.size() < all.size())
      log.info("this call: member " + std::to_string(selected.front().index) + " (" + selected.front().name + ")");
  }

  if (!params.combine_only) {
    std::unique_ptr<LinearPower> power;
    collective_try(comm, [&] { power = ics_linear_power(params.cosmology, params.transfer, comm); });
    int n_done = 0, n_run = 0;
    double busy = 0;
    for (const SuiteMember& m : selected) {
      const Finished done = finished_flags(params, m, comm);
      int remaining = 0;
      for (const char d : done.flags) remaining += d ? 0 : 1;
      ++n_done;
      const std::string tag = "[" + std::to_string(n_done) + "/" + std::to_string(selected.size()) + "] " + m.name;
      if (remaining == 0) {
        log.info(tag + ": finished earlier, skipped");
        continue;
      }
      const double t0 = MPI_Wtime();
      const MemberWork work = run_member(params, m, done, *power, comm);
      const double took = MPI_Wtime() - t0;
      busy += took;
      ++n_run;
      // The members left cost about what the ones run so far did.
      const int left = static_cast<int>(selected.size()) - n_done;
      std::ostringstream line;
      line << tag << " (seed " << m.seed << ", fNL " << m.fnl << "): " << work.measured << " redshift(s) in "
           << seconds(took) << " (ICs " << seconds(work.ics);
      if (params.evolves()) line << ", PM " << seconds(work.evolve);
      line << ", measured " << seconds(work.measure) << "); elapsed " << seconds(MPI_Wtime() - t_start);
      if (left > 0) line << ", about " << seconds(busy / n_run * left) << " left";
      log.info(line.str());
    }
  }
  if (params.member || params.member_index) {
    log.info("member done; combine with `bispec suite --config ... --combine-only` once every member is");
    return;
  }
  combine_all(params, log, comm);
  forecast_all(params, log, comm);
  log.info("suite done in " + seconds(MPI_Wtime() - t_start) + "; combined files in " + params.output_dir +
           "/combined");
  if (log.is_root() && !params.quiet) log.info("plots: " + plot_command(params.output_dir));
}

}  // namespace bispec
