#include "measure_source.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/input/input_format.hpp"
#include "bispec/input/particle_reader.hpp"
#include "bispec/theory/cosmology.hpp"

namespace bispec {

// The particle half of the read stage's bookkeeping, shared by files and particles in memory.
void take_particle_info(MeasureSource& source) {
  const SnapshotInfo& info = source.particles.info;
  source.box = info.box;
  // PM-evolved lattice ICs keep sub-Poisson discreteness noise too (docs/conventions.md: Evolution).
  source.lattice = info.lattice_ics || info.lattice_evolved;
  source.weights = info.weights;
  source.n_particles = info.n_total;
  source.redshift = info.redshift;
  source.fnl = info.fnl;
  source.fnl_template = info.fnl_template;
  source.seed = info.seed;
  source.provenance = info.provenance;
}

// --rsd-axis (docs/conventions.md: Redshift space): the shift along the axis per km/s of u,
// v_pec / (a H(a)) with H from the header's Omega0 where it has one (flat), else the default
// cosmology, logged with `wrapped` (what crossed the box's edge, or how it is counted).
RedshiftSpaceShift redshift_space_shift(const MeasureSource& source, const Log& log, const std::string& wrapped) {
  const SnapshotInfo& info = source.particles.info;
  CosmologyParams cosmology;
  if (info.omega0) cosmology.omega_m = *info.omega0;
  const double a = 1.0 / (1.0 + info.redshift);
  RedshiftSpaceShift shift;
  shift.axis = *source.params.rsd_axis;
  shift.per_velocity = redshift_space_shift_per_velocity(a, Background(cosmology).hubble_rate(info.redshift));
  log.info("redshift space along " + std::string(axis_name(shift.axis)) + ": " +
           short_number(shift.per_velocity, 6) + " Mpc/h per km/s of u (Omega_m = " +
           short_number(cosmology.omega_m, 6) + ", z = " + short_number(info.redshift, 6) + "), " + wrapped);
  return shift;
}

// --rsd-axis: this rank's particles moved along the axis by v_pec / (a H(a)), the velocities then
// dropped. A streamed snapshot is moved chunk by chunk as it is read (density_modes_from_stream).
// Collective (a rank without velocities for its particles fails every rank).
void move_to_redshift_space(MeasureSource& source, const Log& log, MPI_Comm comm) {
  if (!source.params.rsd_axis || source.stream) return;
  ParticleSet& p = source.particles.particles;
  if (any_rank_failed(comm, p.vel.size() == p.pos.size()))
    throw Error(source.params.input, "has no velocities: --rsd-axis needs them");
  const RedshiftSpaceShift shift = redshift_space_shift(source, log, "each particle moved");
  std::uint64_t crossed = shift_to_redshift_space(p.pos.data(), p.vel.data(), p.size(), shift.axis,
                                                  shift.per_velocity, source.box);
  MPI_Allreduce(MPI_IN_PLACE, &crossed, 1, MPI_UINT64_T, MPI_SUM, comm);
  std::vector<double>().swap(p.vel);
  std::vector<std::uint64_t>().swap(p.id);
  log.info("redshift space: " + std::to_string(crossed) + " particles wrapped");
}

namespace {

// Rank 0 looks at the file; a rank that saw another format would read it with another reader.
InputFormat resolve_format(const MeasureParams& params, MPI_Comm comm) {
  if (params.format != InputFormat::Auto) return params.format;
  return static_cast<InputFormat>(
      root_decides<int>(comm, [&] { return static_cast<int>(detect_format(params.input, "", !params.columns.empty())); }));
}


// The mesh half of the read stage: the mesh file's header (the mesh itself is read slab by slab
// with the fields stage).
void read_mesh_header(MeasureSource& source, StageTimer& timer, MPI_Comm comm) {
  const MeasureParams& params = source.params;
  MeshInfo& mesh = source.mesh;
  mesh = read_mesh_info(params.input, params.dataset, comm);
  if (source.ngrid != 0 && source.ngrid != mesh.ngrid) {
    throw Error(params.input, "mesh is " + std::to_string(mesh.ngrid) + "^3 but --ngrid " +
                                  std::to_string(source.ngrid) + " was given");
  }
  source.ngrid = mesh.ngrid;
  if (params.box > 0 && mesh.box > 0 && !params.override_header && std::abs(params.box - mesh.box) > 1e-6 * mesh.box)
    throw Error("--box", short_number(params.box, 12) + " Mpc/h contradicts " + params.input +
                             ", whose BoxSize attribute says " + short_number(mesh.box, 12) +
                             " Mpc/h; add --override-header to use it anyway");
  source.box = params.box > 0 ? params.box : mesh.box;
  source.redshift = mesh.redshift;
  source.fnl = mesh.fnl;
  source.fnl_template = mesh.fnl_template;
  source.seed = mesh.seed;
  timer.done("mesh " + std::to_string(source.ngrid) + "^3");
}

// The particle half of the read stage: a snapshot opened to be read in chunks with the assignment
// (in redshift space, each chunk moved as it is read), or a catalogue read whole.
void read_particle_source(MeasureSource& source, InputFormat format, StageTimer& timer, const Log& log,
                          MPI_Comm comm) {
  const MeasureParams& params = source.params;
  if (source.ngrid == 0) throw Error("--ngrid", "required for particle input");
  ParticleReadOptions options;
  options.length_unit = params.length_unit;
  options.box_override = params.box;
  options.override_header = params.override_header;
  options.ptypes = params.ptypes;
  options.catalog = params.catalog;
  options.weight = params.weight;
  options.mass_min = params.mass_min;
  options.mass_max = params.mass_max;
  options.columns = params.columns;
  options.velocities = params.in_redshift_space();
  options.ids = false;
  source.stream = open_particle_stream(format, params.input, options, comm);
  if (source.stream)
    source.particles.info = source.stream->info();
  else
    source.particles = read_particles(format, params.input, options, comm);
  take_particle_info(source);
  move_to_redshift_space(source, log, comm);
  const SnapshotInfo& info = source.particles.info;
  std::ostringstream detail;
  detail << info.n_total << (source.catalog ? " objects " : " particles ") << (source.stream ? "in " : "from ")
         << info.files.size() << " file(s), box " << source.box << " Mpc/h";
  if (source.stream) detail << " (headers; the particles are read in chunks with the assignment)";
  if (info.n_wrapped > 0) detail << ", " << info.n_wrapped << " wrapped into the box";
  timer.done(detail.str());
}

// The read stage of one input (`label` names it in the log when there are several).
MeasureSource read_source(const MeasureParams& params, const std::string& label, const Log& log, MPI_Comm comm) {
  MeasureSource source;
  source.params = params;
  const InputFormat format = resolve_format(params, comm);
  source.is_mesh = format == InputFormat::MeshHdf5;
  source.catalog = format == InputFormat::GadgetGroups || format == InputFormat::Hdf5Columns ||
                   format == InputFormat::Text || format == InputFormat::Npy;
  source.ngrid = params.ngrid;
  StageTimer timer(log, comm, "read" + label);
  if (source.is_mesh && params.in_redshift_space())
    throw Error(params.input, "is a mesh: --rsd-axis moves particles (measure a redshift-space mesh with --los)");
  if (source.is_mesh)
    read_mesh_header(source, timer, comm);
  else
    read_particle_source(source, format, timer, log, comm);
  return source;
}


// Whether two inputs of one file select the same objects with the same weights: then they are
// one tracer, whose shot noise their cross-spectra share (docs/conventions.md: Estimators).
bool same_objects(const MeasureParams& a, const MeasureParams& b) {
  return a.format == b.format && a.dataset == b.dataset && a.length_unit == b.length_unit && a.ptypes == b.ptypes &&
         a.catalog == b.catalog && a.weight == b.weight && a.mass_min == b.mass_min && a.mass_max == b.mass_max &&
         to_string(a.columns) == to_string(b.columns);
}

// Whether two inputs' settings give the same density field from the same objects.
bool same_field_settings(const MeasureParams& a, const MeasureParams& b) {
  return same_objects(a, b) && a.mesh_kind == b.mesh_kind && a.mas == b.mas && a.interlace == b.interlace &&
         a.deconvolve == b.deconvolve;
}

// Which inputs are the same objects (decided on rank 0, which looks at the file system, and
// broadcast): tracer[k] = the first input with k's file and selection. Inputs of one file that
// select differently (other mass cuts, weights, types) count as different tracers.
std::vector<int> tracers_of(const std::vector<MeasureParams>& inputs, MPI_Comm comm) {
  return root_decides<std::vector<int>>(comm, [&] {
    std::vector<int> tracer(inputs.size());
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      tracer[k] = static_cast<int>(k);
      for (std::size_t j = 0; j < k; ++j) {
        std::error_code ec;
        const auto a = std::filesystem::weakly_canonical(inputs[j].input, ec);
        const auto b = std::filesystem::weakly_canonical(inputs[k].input, ec);
        if (!ec && a == b && same_objects(inputs[j], inputs[k])) {
          tracer[k] = tracer[j];
          break;
        }
      }
    }
    return tracer;
  });
}

}  // namespace

// Every input on one mesh of one box: the box sides must agree, and so must the sizes of meshes;
// particle inputs take the grid of the first input (a mesh's when --ngrid is not given).
void on_one_mesh(std::vector<MeasureSource>& sources) {
  for (std::size_t k = 1; k < sources.size(); ++k) {
    const MeasureSource& a = sources.front();
    const MeasureSource& b = sources[k];
    if (std::abs(b.box - a.box) > 1e-9 * std::max(a.box, b.box))
      throw Error(b.params.input, "box " + short_number(b.box, 12) + " Mpc/h differs from the first input's " +
                                      short_number(a.box, 12) + " Mpc/h (" + a.params.input + ")");
    if (b.ngrid != a.ngrid && (a.is_mesh || b.is_mesh))
      throw Error(b.params.input, "grid " + std::to_string(b.ngrid) + "^3 differs from the first input's " +
                                      std::to_string(a.ngrid) + "^3 (" + a.params.input +
                                      "); all inputs are measured on one mesh");
    if (b.ngrid != a.ngrid) sources[k].ngrid = a.ngrid;
  }
  for (MeasureSource& s : sources)
    if (s.ngrid == 0) s.ngrid = sources.front().ngrid;
}


std::vector<MeasureSource> read_sources(const MeasureParams& params, const Log& log, MPI_Comm comm) {
  const int n_inputs = params.n_inputs();
  std::vector<MeasureParams> inputs;
  for (int k = 0; k < n_inputs; ++k) inputs.push_back(params.for_input(k));
  const std::vector<int> tracer = tracers_of(inputs, comm);
  std::vector<MeasureSource> sources;
  for (int k = 0; k < n_inputs; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    int field = k;
    for (int j = 0; j < k; ++j)
      if (tracer[static_cast<std::size_t>(j)] == tracer[kk] && same_field_settings(inputs[static_cast<std::size_t>(j)], inputs[kk]))
        field = sources[static_cast<std::size_t>(j)].field;
    const std::string label = n_inputs > 1 ? std::string(" ") + "ABC"[k] : std::string();
    if (field != k) {
      // The same file with the same settings: the same density field, not read again. Its
      // metadata are copied; its particles stay with the first input.
      MeasureSource& same = sources[static_cast<std::size_t>(field)];
      ParticleInput held = std::move(same.particles);
      MeasureSource copy = same;
      same.particles = std::move(held);
      copy.params = inputs[kk];
      copy.tracer = tracer[kk];
      log.info("read" + label + ": the same field as input " + "ABC"[field]);
      sources.push_back(std::move(copy));
      continue;
    }
    sources.push_back(read_source(inputs[kk], label, log, comm));
    sources.back().field = field;
    sources.back().tracer = tracer[kk];
  }
  on_one_mesh(sources);
  return sources;
}

// The source of particles in memory: their metadata from `particles.info` (`params.box` still
// overrides the box), moved into redshift space with --rsd-axis.
MeasureSource particle_source(ParticleInput particles, const MeasureParams& params, const Log& log, MPI_Comm comm) {
  if (params.ngrid == 0) throw Error("--ngrid", "required for particle input");
  MeasureSource source;
  source.params = params;
  source.ngrid = params.ngrid;
  source.particles = std::move(particles);
  take_particle_info(source);
  if (params.box > 0) source.box = params.box;
  move_to_redshift_space(source, log, comm);
  return source;
}

// The source of a whole mesh in memory: its metadata from `mesh` (`params.box` still overrides the box).
MeasureSource mesh_source(const MeshArray& mesh, const MeasureParams& params) {
  if (params.ngrid != 0 && params.ngrid != mesh.ngrid)
    throw Error(mesh.label, "mesh is " + std::to_string(mesh.ngrid) + "^3 but --ngrid " +
                                std::to_string(params.ngrid) + " was given");
  if (params.in_redshift_space())
    throw Error(mesh.label, "is a mesh: --rsd-axis moves particles (measure a redshift-space mesh with --los)");
  MeasureSource source;
  source.params = params;
  source.is_mesh = true;
  source.mesh_array = &mesh;
  source.ngrid = mesh.ngrid;
  source.box = params.box > 0 ? params.box : mesh.box;
  if (!(source.box > 0)) throw Error(mesh.label, "needs a box size > 0 (Mpc/h)");
  source.redshift = mesh.redshift;
  source.fnl = mesh.fnl;
  source.seed = mesh.seed;
  return source;
}


// The source of particles painted in memory: their metadata (and shot noise) from the mesh, its
// scheme, interlacing, grid and box those of `params` (an Error naming the one that differs).
MeasureSource painted_source(const PaintedMesh& mesh, const MeasureParams& params) {
  const std::string& label = mesh.info.path;
  const auto n = static_cast<int>(mesh.plain.layout().n);
  if (params.ngrid != 0 && params.ngrid != n)
    throw Error(label, "painted on " + std::to_string(n) + "^3 but --ngrid " + std::to_string(params.ngrid) +
                           " was given");
  if (params.mas != mesh.mas)
    throw Error(label, std::string("painted with ") + to_string(mesh.mas) + " but --mas " + to_string(params.mas) +
                           " was given");
  if (params.interlace != mesh.interlaced())
    throw Error(label, std::string("painted ") + (mesh.interlaced() ? "with" : "without") +
                           " interlacing; --interlace must say the same");
  if (params.box > 0 && std::abs(params.box - mesh.box) > 1e-12 * mesh.box)
    throw Error(label, "painted in a box of " + short_number(mesh.box, 12) + " Mpc/h but --box " +
                           short_number(params.box, 12) + " was given");
  if (params.in_redshift_space())
    throw Error(label, "is painted already: --rsd-axis moves particles before they are assigned");
  MeasureSource source;
  source.params = params;
  source.painted = &mesh;
  source.ngrid = n;
  source.particles.info = mesh.info;
  take_particle_info(source);
  source.box = mesh.box;
  return source;
}

}  // namespace bispec
