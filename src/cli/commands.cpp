#include "bispec/cli/commands.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "bispec/cli/evolve_options.hpp"
#include "bispec/cli/combine_options.hpp"
#include "bispec/cli/fisher_options.hpp"
#include "bispec/cli/ics_options.hpp"
#include "bispec/cli/shapes_options.hpp"
#include "bispec/cli/options.hpp"
#include "bispec/cli/suite_options.hpp"
#include "bispec/combine/run_combine.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/evolve/run_evolve.hpp"
#include "bispec/example/demo_snapshot.hpp"
#include "bispec/fisher/run_fisher.hpp"
#include "bispec/ics/run_ics.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/suite/run_suite.hpp"
#include "bispec/theory/run_theory.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

using Args = std::vector<std::string>;

void print_on_root(MPI_Comm comm, const std::string& text) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  }
}

bool asks_for_help(const Args& args) {
  return std::any_of(args.begin(), args.end(),
                     [](const std::string& a) { return a == "--help" || a == "-h"; });
}

// Every rank parses the same argv (and reads the same --config file); `validate` runs on rank 0
// only, since its output and input checks look at the file system, which need not look the same
// from every node (a folder on node-local disk), and only rank 0 writes. Its verdict is every
// rank's: an error is thrown on every rank (collective_try).
template <class Parse, class Validate>
auto parsed_on_every_rank(MPI_Comm comm, Parse parse, Validate validate) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  decltype(parse()) params;
  collective_try(comm, [&] {
    params = parse();
    if (rank == 0) validate(params);
  });
  return params;
}

int measure_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, measure_usage());
    return 0;
  }
  const MeasureParams params = parsed_on_every_rank(comm, [&] { return parse_measure_args(args); },
                                                   [](const MeasureParams& p) { p.validate(); });
  run_measure(params, comm);
  return 0;
}

std::string example_usage() {
  return "Usage: [mpirun -np R] bispec example --output STEM [options]\n"
         "\n"
         "Writes the built-in demonstration snapshot STEM.hdf5 (Gadget-4 layout): a Zel'dovich-displaced\n"
         "lattice from a Gaussian field with a BBKS spectrum (sigma8 = 0.81). Options:\n"
         "\n" +
         example_options_help();
}

void validate_example(const ExampleParams& params) {
  if (params.stem.empty()) throw Error("--output", "is required (the snapshot is written to STEM.hdf5)");
  const int np = params.snapshot.particles_per_side;
  if (np < 4 || np % 2 != 0)
    throw Error("--particles", "must be an even number >= 4, got " + std::to_string(np));
  if (!(params.snapshot.box > 0)) throw Error("--box", "must be > 0");
  const std::string file = params.stem + ".hdf5";
  if (std::filesystem::is_directory(file)) throw Error(file, "is a directory, not a file (--output)");
  if (!params.overwrite && std::filesystem::exists(file))
    throw Error(file, "exists; use --overwrite to replace it");
  check_output_folder(file);
}

int example_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, example_usage());
    return 0;
  }
  const ExampleParams params = parsed_on_every_rank(comm, [&] { return parse_example_args(args); },
                                             [](const ExampleParams& p) { validate_example(p); });
  for (const std::string& file : write_demo_snapshot(params.stem, params.snapshot, comm))
    if (!params.quiet) print_on_root(comm, "wrote " + file + "\n");
  return 0;
}

std::string theory_usage() {
  std::string text =
      "Usage: [mpirun -np R] bispec theory ACTION [options]\n"
      "\n"
      "Perturbation theory for the paper's cosmology (docs/conventions.md: Initial conditions, Default "
      "cosmology and Theory): linear P with EH98 (or a CAMB\n"
      "transfer file), the one-loop power spectrum P22 + P13 + P12 (paper eq. 12), the tree-level\n"
      "bispectrum B0 (primordial: local, equilateral or orthogonal template) + B112 (gravity), the\n"
      "SC01 fitting formula, and the one-loop bispectrum with local fNL (paper eq. 16). Actions:\n"
      "\n"
      "  summary      print D, f, sigma8 (at z), k_nl and the cosmology as `name: value` lines\n"
      "  power        table `k P_lin P_nowiggle` at nk log-spaced k; with --one-loop also\n"
      "               `P22 P13 P12 P_1loop` (P_1loop = P_lin + P22 + P13 + P12), the k shared among ranks\n"
      "  bispectrum   table `k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle` (with --from: `i1 i2 i3`\n"
      "               first, at the effective triangles of a `measure` or `combine` file, whose redshift\n"
      "               and fnl are the defaults of --z and --fnl); with --one-loop also `B222 B123I\n"
      "               B123II B114 B112II B122I B122II B113I B113II B_1loop Q_tree Q_1loop`, the triangles\n"
      "               shared among ranks (~0.06 s each); --kir K cuts the internal P_phi of B112II below K\n"
      "               (default with --from: 2 pi / box_size; with --triangles required unless\n"
      "               fNL = 0, where B112II vanishes)\n"
      "\n"
      "--output T.h5 (or .hdf5) writes HDF5: one dataset per column in group `power` or `bispectrum`, the\n"
      "model (z, fnl, transfer, cosmology, D, f, sigma8, k_nl) as root attributes; any other name, text.\n";
  for (const TheoryAction action : {TheoryAction::summary, TheoryAction::power, TheoryAction::bispectrum})
    text += std::string("\nbispec theory ") + to_string(action) + " options:\n" + theory_options_help(action);
  return text;
}

int theory_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, theory_usage());
    return 0;
  }
  const TheoryParams params = parsed_on_every_rank(comm, [&] { return parse_theory_args(args); },
                                             [](const TheoryParams& p) { p.validate(); });
  run_theory(params, comm);
  return 0;
}

std::string ics_usage() {
  return "Usage: [mpirun -np R] bispec ics --particles NP --seed S --output STEM [options]\n"
         "\n"
         "Local-fNL initial conditions (docs/conventions.md: Initial conditions, Realization suites and Default cosmology): a Gaussian potential phi from a counter-based stream\n"
         "(the same field at any rank count), Phi = phi + fNL (phi^2 - <phi^2>), delta_L = M(k,z) Phi with\n"
         "EH98 (or a CAMB transfer file), and Zel'dovich or 2LPT displacements of an NP^3 lattice, written\n"
         "in parallel as a Gadget-4-layout HDF5 snapshot (Mpc/h, km/s as u = v/sqrt(a), 1e10 Msun/h).\n"
         "Options (also INI keys for --config, section [ics]):\n"
         "\n" +
         ics_options_help();
}

int ics_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, ics_usage());
    return 0;
  }
  const IcsParams params = parsed_on_every_rank(comm, [&] { return parse_ics_args(args); },
                                             [](const IcsParams& p) { p.validate(); });
  run_ics(params, comm);
  return 0;
}

std::string evolve_usage() {
  return "Usage: [mpirun -np R] bispec evolve --input ICS --output STEM [--redshifts 2,1,0] [options]\n"
         "\n"
         "Particle-mesh N-body (docs/conventions.md: Evolution): kick-drift-kick steps with FastPM's\n"
         "growth-based kick and drift factors (Feng et al. 2016; linear growth is exact at any step count),\n"
         "CIC assignment onto a PM mesh shifted by half a cell, Poisson's equation in Fourier space with a\n"
         "kernel that is exact on the particle lattice and becomes FastPM's four-point finite differences as\n"
         "the lattice dissolves (docs/evolve.md: The PM force), CIC force interpolation, a periodic box.\n"
         "Reads initial conditions with velocities; the cosmology comes from their header where it has\n"
         "one. Writes one Gadget-4-layout HDF5 snapshot STEM_zZ.hdf5 per redshift (Mpc/h, km/s as\n"
         "u = v/sqrt(a), IDs kept).\n"
         "Options (also INI keys for --config, section [evolve]):\n"
         "\n" +
         evolve_options_help();
}

int evolve_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, evolve_usage());
    return 0;
  }
  EvolveParams params;
  collective_try(comm, [&] {
    params = parse_evolve_args(args);
    params.validate();
  });
  run_evolve(params, comm);
  return 0;
}

std::string combine_usage() {
  return "Usage: [mpirun -np R] bispec combine --output OUT.h5 [options] FILE...\n"
         "\n"
         "Combines `bispec measure` results of a realization suite (docs/conventions.md: Realization suites): members are paired by seed\n"
         "and split by fnl (0, +f, optionally -f); ratio, difference and even part are formed per\n"
         "realization, then averaged, with the error on the mean. When no member has a nonzero fnl\n"
         "(fnl = 0 or unlabelled), every file is one realization and only the means and errors of B_G,\n"
         "Q_G and P_G are written; a single file works too (errors NaN). Writes OUT.h5 and, beside it, the\n"
         "shape-set tables OUT.equilateral.txt, OUT.isosceles.txt, OUT.squeezed.txt, OUT.generic1.txt, ...\n"
         "Options:\n"
         "\n" +
         combine_options_help();
}

int combine_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, combine_usage());
    return 0;
  }
  const CombineParams params = parsed_on_every_rank(comm, [&] { return parse_combine_args(args); },
                                             [](const CombineParams& p) { p.validate(); });
  run_combine(params, comm);
  return 0;
}

std::string fisher_usage() {
  return "Usage: [mpirun -np R] bispec fisher --output OUT [options] MEMBER... | SUITE_DIR\n"
         "\n"
         "sigma(fNL) = F^(-1/2), F = d^T C^-1 d, from the paired members of a realization suite (docs/fisher.md):\n"
         "members are paired by seed and split by fnl as in `bispec combine` (0, +f and -f for every seed);\n"
         "dX/dfNL = [X(+f) - X(-f)] / 2f seed by seed, X the P shells and B triangles; C the Gaussian\n"
         "prediction, the sample covariance of the fNL = 0 members (with the Hartlap factor) or the sample\n"
         "one shrunk towards the Gaussian one. Writes OUT.txt, the table `kmax sigma_P sigma_B sigma_PB`\n"
         "(a point is used when its largest bin centre is <= kmax), and OUT.h5 with the derivatives,\n"
         "covariances and scan. A folder is a suite's results tree (its members/*/z*.h5) or a folder of\n"
         "member files (*.h5); members at several redshifts give OUT.zZ.txt and OUT.zZ.h5 for each.\n"
         "Options:\n"
         "\n" +
         fisher_options_help();
}

int fisher_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, fisher_usage());
    return 0;
  }
  const FisherParams params = parsed_on_every_rank(comm, [&] { return parse_fisher_args(args); },
                                                   [](const FisherParams& p) { p.validate(); });
  run_fisher(params, comm);
  return 0;
}

std::string shapes_usage() {
  return "Usage: [mpirun -np R] bispec shapes --input FILE.h5 [--output STEM] [options]\n"
         "\n"
         "Writes the paper's shape sets (docs/conventions.md: Realization suites) of one `bispec measure` or\n"
         "`bispec combine` output as text tables, one per set: STEM.equilateral.txt B(k,k,k),\n"
         "STEM.isosceles.txt B(2k,2k,k), STEM.squeezed.txt B(dk,k,k), STEM.generic1.txt, ... B(k1,k2,theta).\n"
         "Each loads with numpy.loadtxt; its last '#' line names the columns, and `# x_column = ...` the\n"
         "one to plot against. A measurement's rows carry B, Q, the P's and the Gaussian error\n"
         "B_err_gauss; a combined file's the means and errors on the mean. Options:\n"
         "\n" +
         shapes_options_help();
}

int shapes_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, shapes_usage());
    return 0;
  }
  ShapesParams params;
  collective_try(comm, [&] { params = parse_shapes_args(args); });
  run_shapes(params, comm);  // checks the files on rank 0
  return 0;
}

std::string suite_usage() {
  return "Usage: [mpirun -np R] bispec suite [--config suite.ini] [options]\n"
         "\n"
         "The paper's study (docs/conventions.md: Realization suites): realizations x fNL (0, +F, -F) x redshifts of local-fNL initial\n"
         "conditions (bispec ics), each measured in memory (bispec measure), then combined per redshift\n"
         "(bispec combine) with tree-level theory and a sigma(fNL) forecast (bispec fisher) beside it.\n"
         "Without --config it runs the built-in default:\n"
         "8 realizations x fNL 0, +-100 x z = 0, 1, 2 of 128^3 particles in 800 Mpc/h on a 128^3 mesh, bispectra to k = 0.17 h/Mpc.\n"
         "Finished members are skipped, so a killed job resumes; --member-index I runs one member (array\n"
         "jobs) and --combine-only the last step. Options (also INI keys for --config, section [suite]):\n"
         "\n" +
         suite_options_help();
}

int suite_command(const Args& args, MPI_Comm comm) {
  if (asks_for_help(args)) {
    print_on_root(comm, suite_usage());
    return 0;
  }
  const SuiteParams params = parsed_on_every_rank(comm, [&] { return parse_suite_args(args); },
                                             [](const SuiteParams& p) { p.validate(); });
  run_suite(params, comm);
  return 0;
}

struct Subcommand {
  const char* name;
  const char* summary;
  std::string (*usage)();
  int (*run)(const Args& args, MPI_Comm comm);
};

// In the order of `bispec --help`: the measurement, then the study around it.
const Subcommand kSubcommands[] = {
    {"measure", "P(k) and B(k1,k2,k3) of a snapshot or mesh", measure_usage, measure_command},
    {"ics", "local-fNL initial conditions as a Gadget-4 HDF5 snapshot", ics_usage, ics_command},
    {"evolve", "particle-mesh N-body from ICs to snapshots at given redshifts", evolve_usage, evolve_command},
    {"suite", "realizations x fNL x redshifts: ICs, measurements, combination", suite_usage, suite_command},
    {"combine", "mean and error of a realization suite (G / NG, or Gaussian only)", combine_usage,
     combine_command},
    {"fisher", "sigma(fNL) forecast from a suite's paired realizations", fisher_usage, fisher_command},
    {"shapes", "shape-set tables (equilateral, isosceles, squeezed, generic) of one output", shapes_usage,
     shapes_command},
    {"theory", "predictions: linear and one-loop P, tree-level B, SC01", theory_usage, theory_command},
    {"example", "write the built-in demonstration snapshot", example_usage, example_command},
};

const Subcommand& find_subcommand(const std::string& name) {
  for (const auto& command : kSubcommands)
    if (name == command.name) return command;
  std::string known;
  for (const auto& command : kSubcommands) known += (known.empty() ? "" : ", ") + std::string(command.name);
  throw Error(name, "unknown subcommand; known subcommands: " + known + " (see bispec --help)");
}

}  // namespace

std::string program_usage() {
  std::string text = std::string("bispec ") + version_string +
                     ": FFT power spectrum and bispectrum of periodic N-body snapshots\n"
                     "\n"
                     "Usage: [mpirun -np R] bispec SUBCOMMAND [options]\n"
                     "\n"
                     "Subcommands:\n";
  for (const auto& command : kSubcommands) {
    std::string name = std::string("  ") + command.name;
    name.resize(std::max<std::size_t>(name.size() + 2, 14), ' ');
    text += name + command.summary + "\n";
  }
  text +=
      "  help [SUBCOMMAND]\n"
      "\n"
      "  --help      this text\n"
      "  --version   print the version\n"
      "\n"
      "Run `bispec SUBCOMMAND --help` for its options.\n";
  return text;
}

std::string measure_usage() {
  return "Usage: [mpirun -np R] bispec measure --input PATH --output OUT.h5 [options]\n"
         "\n"
         "Measures P(k) in every shell up to k_Ny and B(k1,k2,k3) for every triangle of shells up to kmax,\n"
         "with exact triangle counts, effective triangles and Gaussian errors. Options (also INI keys for\n"
         "--config, without the \"--\"; `--flag=value` works too):\n"
         "\n" +
         measure_options_help();
}

int run_command_line(const std::vector<std::string>& args, MPI_Comm comm) {
  if (args.empty()) throw Error("missing subcommand; run `bispec --help` for the list");
  const std::string& first = args.front();
  if (first == "--help" || first == "-h") {
    print_on_root(comm, program_usage());
    return 0;
  }
  if (first == "--version") {
    print_on_root(comm, std::string("bispec ") + version_string + "\n");
    return 0;
  }
  if (first == "help") {
    print_on_root(comm, args.size() > 1 ? find_subcommand(args[1]).usage() : program_usage());
    return 0;
  }
  const Subcommand& command = find_subcommand(first);
  return command.run(Args(args.begin() + 1, args.end()), comm);
}

FailureHandshake::FailureHandshake(MPI_Comm comm) : comm_(comm) { MPI_Comm_dup(comm, &handshake_comm_); }

FailureHandshake::~FailureHandshake() {
  if (handshake_comm_ != MPI_COMM_NULL) MPI_Comm_free(&handshake_comm_);
}

int FailureHandshake::exit_status(const std::string& message, double grace_seconds) const {
  int rank = 0;
  MPI_Comm_rank(handshake_comm_, &rank);
  std::fflush(stdout);
  MPI_Request arrived;
  MPI_Ibarrier(handshake_comm_, &arrived);
  const double deadline = MPI_Wtime() + grace_seconds;
  int everyone_failed = 0;
  for (;;) {
    MPI_Test(&arrived, &everyone_failed, MPI_STATUS_IGNORE);
    if (everyone_failed || MPI_Wtime() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (everyone_failed) {
    if (rank == 0) std::fprintf(stderr, "bispec: %s\n", message.c_str());
    std::fflush(stderr);
    return 1;
  }
  std::fprintf(stderr, "bispec: %s (on rank %d only; aborting the other ranks)\n", message.c_str(), rank);
  std::fflush(stderr);
  MPI_Abort(comm_, 1);
  return 1;
}

}  // namespace bispec
