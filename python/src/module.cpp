// The Python module's native part, bispec._bispec: the library's measurement on numpy arrays, its
// result files, and `bispec theory`, with the command line's option tables and checks. The pure-Python
// package (python/bispec/) turns keyword arguments into option pairs and wraps the results.
#include <mpi.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#if defined(BISPEC_WITH_MPI4PY)
#include <mpi4py/mpi4py.h>
#endif

#include "bispec/cli/options.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/threads.hpp"
#include "bispec/combine/combined.hpp"
#include "bispec/core/error.hpp"
#include "bispec/estimate/columns.hpp"
#include "bispec/estimate/measurement.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/io/hdf5_handle.hpp"
#include "bispec/io/measurement_writer.hpp"
#include "bispec/io/memory_input.hpp"
#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/measure.hpp"
#include "bispec/theory/run_theory.hpp"
#include "bispec/version.hpp"

namespace py = pybind11;

namespace bispec {

namespace {

using Options = std::vector<std::pair<std::string, std::string>>;

// MPI and FFTW for the life of the interpreter. MPI is initialised here only when nobody (mpi4py, an
// embedding program) has done it, and then finalised at exit by us alone.
struct Runtime {
  bool initialised_mpi = false;
  std::optional<FftwMpiSession> fftw;
};
Runtime& runtime() {
  static Runtime r;
  return r;
}

void start_runtime() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    // FUNNELED, as the program: OpenMP threads compute, only the calling thread talks MPI.
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    runtime().initialised_mpi = true;
  }
  runtime().fftw.emplace();
}

void stop_runtime() {
  Runtime& r = runtime();
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) r.fftw.reset();  // FFTW-MPI's clean-up needs MPI
  if (r.initialised_mpi && !finalised) MPI_Finalize();
  r.initialised_mpi = false;
}

// One computation at a time: FFTW's planner and the library's thread settings are process-wide.
std::mutex& compute_mutex() {
  static std::mutex m;
  return m;
}

MPI_Comm to_comm(const py::object& comm) {
  if (comm.is_none()) return MPI_COMM_WORLD;
#if defined(BISPEC_WITH_MPI4PY)
  static bool imported = false;
  if (!imported) {
    if (import_mpi4py() < 0) throw py::error_already_set();
    imported = true;
  }
  if (!PyObject_TypeCheck(comm.ptr(), &PyMPIComm_Type))
    throw py::type_error("comm must be an mpi4py communicator (mpi4py.MPI.Comm), got " +
                         std::string(py::str(comm.get_type())));
  MPI_Comm* handle = PyMPIComm_Get(comm.ptr());
  if (!handle) throw py::error_already_set();
  if (*handle == MPI_COMM_NULL) throw py::value_error("comm is MPI.COMM_NULL");
  return *handle;
#else
  throw py::value_error("this bispec module was built without mpi4py: comm= cannot be used");
#endif
}

// `bispec measure` settings from (name, value) pairs, through the command line's parser and checks:
// every pair is the flag --name=value, so a bad one raises the command line's message.
MeasureParams measure_params(const Options& options) {
  std::vector<std::string> args;
  for (const auto& [name, value] : options) args.push_back("--" + name + "=" + value);
  MeasureParams params = parse_measure_args(args);
  params.validate_settings();
  return params;
}

template <class Work>
Measurement compute(Work work) {
  std::lock_guard<std::mutex> lock(compute_mutex());
  py::gil_scoped_release release;
  return work();
}

template <class T>
py::array_t<T> to_numpy(const std::vector<T>& values) {
  return py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data());
}

// Every column `table` has, named and ordered as in the output file (the shared column descriptions
// of estimate/columns.hpp: the optional multipoles only when measured).
template <class Table>
void add_columns(py::dict& d, const Table& table, const Columns<Table>& columns) {
  for (const Column<Table>& c : present_columns(table, columns))
    visit_column(table, c, [&](const auto& values) { d[py::str(c.name)] = to_numpy(values); });
}

py::dict power_dict(const PowerSpectrumTable& p) {
  py::dict d;
  add_columns(d, p, power_columns());
  return d;
}

py::dict bispectrum_dict(const BispectrumTable& b) {
  py::dict d;
  add_columns(d, b, bispectrum_columns());
  return d;
}

// The root attributes of the output file, as the file holds them.
py::dict measurement_attrs(const Measurement& m) {
  py::dict a;
  a["box_size"] = m.box_size;
  a["ngrid"] = m.ngrid;
  a["bispectrum_measured"] = m.bispectrum_measured ? 1 : 0;
  if (m.bispectrum_measured) a["shell_grid"] = m.shell_grid;
  a["n_particles"] = m.n_particles;
  a["mas"] = m.mas;
  a["interlacing"] = m.interlacing ? 1 : 0;
  a["dk"] = m.dk;
  a["kmin"] = m.kmin;
  a["kmax"] = m.kmax;
  a["shot_noise"] = m.shot_noise;
  a["shot_noise_mode"] = m.shot_noise_mode;
  a["shot_noise_exceeds_power"] = m.shot_noise_exceeds_power;
  if (!m.shot_noise_warning.empty()) a["shot_noise_warning"] = m.shot_noise_warning;
  a["redshift"] = m.redshift;
  a["input"] = m.input;
  a["n_ranks"] = m.n_ranks;
  a["version"] = m.version;
  if (m.fnl) a["fnl"] = *m.fnl;
  if (m.fnl) a["fnl_template"] = to_string(m.fnl_template);
  if (m.seed) a["seed"] = *m.seed;
  if (!m.los.empty()) a["los"] = m.los;
  if (!m.provenance.made_by.empty()) a["fields_made_by"] = m.provenance.made_by;
  for (const auto& [name, value] : m.provenance.numbers) a[py::str("fields_" + name)] = value;
  // Several inputs: each one's own attributes (NAME_A, NAME_B, ...) and the bispectra measured.
  for (const InputSummary& in : m.inputs) {
    const std::string x = "_" + in.letter;
    a[py::str("input" + x)] = in.input;
    a[py::str("n_particles" + x)] = in.n_particles;
    a[py::str("mas" + x)] = in.mas;
    a[py::str("interlacing" + x)] = in.interlacing ? 1 : 0;
    a[py::str("shot_noise" + x)] = in.shot_noise;
    a[py::str("shot_noise_mode" + x)] = in.shot_noise_mode;
  }
  if (m.several_inputs() && m.bispectrum_measured) a["combinations"] = combination_letters(m);
  return a;
}

// Every spectrum of a measurement by the name of its group in the output file (spectrum_group), in
// the file's order; the power groups alone when the bispectrum was not measured.
py::dict measurement_groups(const Measurement& m) {
  py::dict groups;
  for (const auto& p : m.power_spectra) groups[py::str(spectrum_group(m, p.key, "power"))] = power_dict(p.table);
  if (m.bispectrum_measured)
    for (const auto& b : m.bispectra)
      groups[py::str(spectrum_group(m, b.key, "bispectrum"))] = bispectrum_dict(b.table);
  return groups;
}

// Mean and error columns as the combined file names them (NAME_mean, NAME_err).
void add_mean_and_error(py::dict& d, const std::string& name, const MeanAndError& s) {
  if (s.mean.empty() && s.err.empty()) return;
  d[py::str(name + "_mean")] = to_numpy(s.mean);
  d[py::str(name + "_err")] = to_numpy(s.err);
}

// A combined multipole column as the file names it: NAME_G_mean, NAME_G_err, NAME_NG_*, ...
void add_combined_multipoles(py::dict& d, const std::vector<CombinedColumn>& columns) {
  for (const CombinedColumn& c : columns) {
    add_mean_and_error(d, c.name + "_G", c.G);
    add_mean_and_error(d, c.name + "_NG", c.NG);
    add_mean_and_error(d, c.name + "_diff", c.diff);
    add_mean_and_error(d, c.name + "_even", c.even);
  }
}

py::dict combined_power_columns(const CombinedPower& p) {
  py::dict d;
  add_columns(d, static_cast<const PowerRows&>(p), power_row_columns());
  add_mean_and_error(d, "P_G", p.P_G);
  add_mean_and_error(d, "P_NG", p.P_NG);
  add_mean_and_error(d, "ratio", p.ratio);
  add_mean_and_error(d, "diff", p.diff);
  add_mean_and_error(d, "even", p.even);
  add_combined_multipoles(d, p.multipoles);
  return d;
}

py::dict combined_bispectrum_columns(const CombinedBispectrum& b) {
  py::dict d;
  add_columns(d, static_cast<const TriangleRows&>(b), triangle_row_columns());
  add_mean_and_error(d, "B_G", b.B_G);
  add_mean_and_error(d, "B_NG", b.B_NG);
  add_mean_and_error(d, "Q_G", b.Q_G);
  add_mean_and_error(d, "ratio", b.ratio);
  add_mean_and_error(d, "diff", b.diff);
  add_mean_and_error(d, "even", b.even);
  add_combined_multipoles(d, b.multipoles);
  return d;
}

py::dict combined_attrs(const CombinedMeasurement& c) {
  py::dict a;
  a["n_realizations"] = c.n_realizations;
  a["fnl"] = c.fnl;
  a["fnl_template"] = to_string(c.fnl_template);
  a["redshift"] = c.redshift;
  a["seeds"] = to_numpy(c.seeds);
  a["has_minus"] = c.has_minus;
  a["box_size"] = c.box_size;
  a["ngrid"] = c.ngrid;
  a["dk"] = c.dk;
  a["kmin"] = c.kmin;
  a["kmax"] = c.kmax;
  a["mas"] = c.mas;
  a["interlacing"] = c.interlacing ? 1 : 0;
  a["version"] = c.version;
  a["inputs"] = c.inputs;
  if (!c.los.empty()) a["los"] = c.los;
  return a;
}

// A float32 or float64 C-ordered array's data (the Python layer has converted anything else).
template <class T>
const T* data_if(const py::array& a) {
  if (!a.dtype().is(py::dtype::of<T>())) return nullptr;
  return static_cast<const T*>(a.data());
}

void check_floating(const py::array& a, const char* name) {
  if (!(a.dtype().is(py::dtype::of<double>()) || a.dtype().is(py::dtype::of<float>())))
    throw py::value_error(std::string(name) + " must be a numeric array, got dtype " +
                          py::str(a.dtype()).cast<std::string>());
  if (!(a.flags() & py::array::c_style)) throw py::value_error(std::string(name) + " must be C-ordered");
}

// This rank's particles as the library takes them, labelled `label` in messages and attributes.
// The arrays stay owned by the caller, who keeps them alive until the measurement ends.
ParticleArrays particle_arrays(const py::array& positions, const py::object& weights,
                               const py::object& velocities, double box, double redshift,
                               const std::string& label) {
  check_floating(positions, label.c_str());
  if (positions.ndim() != 2 || positions.shape(1) != 3)
    throw py::value_error(label + " must have shape (N, 3)");
  ParticleArrays arrays;
  arrays.label = label;
  arrays.pos = data_if<double>(positions);
  arrays.pos_single = data_if<float>(positions);
  arrays.count = static_cast<std::size_t>(positions.shape(0));
  // The Python layer passes float arrays (or None): the data pointers below are theirs.
  if (!weights.is_none()) {
    const auto w = weights.cast<py::array>();
    check_floating(w, "weights");
    if (w.ndim() != 1 || w.shape(0) != positions.shape(0))
      throw py::value_error("weights must have shape (N,), one per particle");
    arrays.weights = data_if<double>(w);
    arrays.weights_single = data_if<float>(w);
  }
  if (!velocities.is_none()) {
    const auto v = velocities.cast<py::array>();
    check_floating(v, "velocities");
    if (v.ndim() != 2 || v.shape(0) != positions.shape(0) || v.shape(1) != 3)
      throw py::value_error("velocities must have shape (N, 3), one row per particle");
    arrays.velocities = data_if<double>(v);
    arrays.velocities_single = data_if<float>(v);
  }
  arrays.box = box;
  arrays.redshift = redshift;
  return arrays;
}

// particle_arrays decided on every rank of `comm` together: a bad array on one rank raises the same
// ValueError on all, before the collectives of the assignment. Collective.
ParticleArrays particle_arrays_on(const py::array& positions, const py::object& weights, const py::object& velocities,
                                  double box, double redshift, MPI_Comm comm) {
  ParticleArrays arrays;
  collective_try(comm, [&] { arrays = particle_arrays(positions, weights, velocities, box, redshift, "positions"); });
  return arrays;
}

// This rank's slab of an ngrid^3 mesh on `comm`, as FFTW-MPI splits it: (first x-plane, planes).
std::pair<long, long> slab_layout(int ngrid, const py::object& comm_object) {
  if (ngrid < 4 || ngrid % 2 != 0)
    throw py::value_error("ngrid: must be an even number >= 4, got " + std::to_string(ngrid));
  const SlabLayout layout = make_slab_layout(ngrid, to_comm(comm_object));
  return {static_cast<long>(layout.local_0_start), static_cast<long>(layout.local_n0)};
}

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

// The side N of the ranks' meshes (the last axis of each 3-d array), the same on every rank: an
// Error on every rank when an array is no (n, N, N) or the ranks disagree. Collective.
int agreed_side(const py::array& delta, const std::string& label, MPI_Comm comm) {
  const bool three = delta.ndim() == 3 && delta.shape(1) == delta.shape(2);
  int sides[2] = {three ? static_cast<int>(delta.shape(2)) : INT32_MAX, three ? -static_cast<int>(delta.shape(2))
                                                                              : INT32_MAX};
  MPI_Allreduce(MPI_IN_PLACE, sides, 2, MPI_INT, MPI_MIN, comm);
  const int n = sides[0], largest = -sides[1];
  collective_try(comm, [&] {
    check_floating(delta, label.c_str());
    if (!three)
      throw Error(label, "must be the whole mesh, a cube (N, N, N), or this rank's slab (local_n, N, N) of "
                         "bispec.slab_layout(N, comm); got shape " + shape_text(delta));
    if (n != largest)
      throw Error(label, "the ranks' meshes have different sides N, from " + std::to_string(n) + " to " +
                             std::to_string(largest));
    if (n < 4 || n % 2 != 0) throw Error(label, "the mesh side must be even and >= 4, got " + std::to_string(n));
  });
  return n;
}

// `delta` on this rank, decided on every rank together (a wrong shape on one rank raises the same
// ValueError on all, none is left in a collective): the whole N^3 mesh, or this rank's slab
// (local_n, N, N) of slab_layout(N, comm). Collective.
MeshArray mesh_array_on(const py::array& delta, double box, double redshift, const std::string& label,
                        MPI_Comm comm) {
  const int n = agreed_side(delta, label, comm);
  const SlabLayout layout = make_slab_layout(n, comm);
  const auto planes = static_cast<py::ssize_t>(layout.local_n0);
  const bool whole = delta.shape(0) == n, slab = delta.shape(0) == planes;
  collective_try(comm, [&] {
    if (!whole && !slab)
      throw Error(label, "shape " + shape_text(delta) + " is neither this rank's slab (" + std::to_string(planes) +
                             ", " + std::to_string(n) + ", " + std::to_string(n) + ") of bispec.slab_layout(" +
                             std::to_string(n) + ", comm) (x-planes from " + std::to_string(layout.local_0_start) +
                             ") nor the whole mesh (" + std::to_string(n) + ", " + std::to_string(n) + ", " +
                             std::to_string(n) + ")");
  });
  MeshArray mesh;
  mesh.label = label;
  mesh.values = data_if<double>(delta);
  mesh.values_single = data_if<float>(delta);
  mesh.ngrid = n;
  if (!whole) {
    mesh.first_plane = layout.local_0_start;
    mesh.planes = layout.local_n0;
  }
  mesh.box = box;
  mesh.redshift = redshift;
  return mesh;
}

// bispec.paint: this rank's particles assigned on `comm` with the settings of `options` (ngrid, mas,
// interlace, threads), through the program's parser, kept for measure(mesh=).
PaintedMesh paint(const py::array& positions, const py::object& weights, double box, const Options& options,
                  const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  const ParticleArrays arrays = particle_arrays_on(positions, weights, py::none(), box, 0.0, comm);
  const MeasureParams params = measure_params(options);
  if (params.ngrid == 0) throw py::value_error("ngrid: required (FFT cells per side, even)");
  std::lock_guard<std::mutex> lock(compute_mutex());
  py::gil_scoped_release release;
  const ScopedThreads threads(resolve_threads(params.threads, comm));
  ParticleInput input = particles_from_arrays(arrays, comm);
  const SlabLayout layout = make_slab_layout(params.ngrid, comm);
  const Log log(comm, params.quiet);
  return paint_particles(std::move(input.particles), input.info, layout, input.info.box, params.mas,
                         params.interlace, log, comm);
}

// A numpy view (planes, N, N) of a painted slab, read-only, keeping `owner` (the Python mesh) alive.
py::array painted_view(const SlabField<double>& field, const py::object& owner) {
  const SlabLayout& l = field.layout();
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(l.local_n0), static_cast<py::ssize_t>(l.n),
                                           static_cast<py::ssize_t>(l.n)},
                 {static_cast<py::ssize_t>(l.n * l.nz_padded()) * d, static_cast<py::ssize_t>(l.nz_padded()) * d, d},
                 field.real(), owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

// Two or three painted meshes, labelled by `options` (--input, --input2, --input3) as measure_several.
Measurement measure_painted_several(const std::vector<py::object>& meshes, const Options& options,
                                    const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  const MeasureParams params = measure_params(options);
  std::vector<const PaintedMesh*> painted;
  for (const py::object& mesh : meshes) painted.push_back(&mesh.cast<const PaintedMesh&>());
  return compute([&] {
    std::vector<MemoryInput> inputs;
    for (const PaintedMesh* mesh : painted) inputs.push_back({ParticleInput(), nullptr, mesh});
    return measure_memory_inputs(std::move(inputs), params, comm);
  });
}

Measurement measure_painted_mesh(const PaintedMesh& mesh, const Options& options, const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  const MeasureParams params = measure_params(options);
  return compute([&] { return measure_painted(mesh, params, comm); });
}

Measurement measure_positions(const py::array& positions, const py::object& weights, const py::object& velocities,
                              double box, const Options& options, double redshift, std::optional<double> omega_m,
                              const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  ParticleArrays arrays = particle_arrays_on(positions, weights, velocities, box, redshift, comm);
  arrays.omega_m = omega_m;
  const MeasureParams params = measure_params(options);
  arrays.fnl = params.fnl;
  arrays.seed = params.seed;
  return compute([&] { return measure_particles(particles_from_arrays(arrays, comm), params, comm); });
}

Measurement measure_delta(const py::array& delta, double box, const Options& options, double redshift,
                          const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  const MeshArray mesh = mesh_array_on(delta, box, redshift, "delta", comm);
  const MeasureParams params = measure_params(options);
  return compute([&] { return measure_mesh(mesh, params, comm); });
}

// Two or three inputs: `positions` (with `weights`, `velocities`: None or one per input) or `deltas`,
// labelled positions[k] or delta[k]; `options` name them as --input, --input2, --input3.
Measurement measure_several(const std::vector<py::array>& positions, const std::vector<py::object>& weights,
                            const std::vector<py::object>& velocities, const std::vector<py::array>& deltas,
                            double box, const Options& options, double redshift, std::optional<double> omega_m,
                            const py::object& comm_object) {
  const MPI_Comm comm = to_comm(comm_object);
  const MeasureParams params = measure_params(options);
  std::vector<ParticleArrays> particles;
  collective_try(comm, [&] {  // as particle_arrays_on, one collective for every input
    for (std::size_t k = 0; k < positions.size(); ++k)
      particles.push_back(particle_arrays(positions[k], weights.at(k), velocities.at(k), box, redshift,
                                          "positions[" + std::to_string(k) + "]"));
  });
  for (ParticleArrays& arrays : particles) {
    arrays.omega_m = omega_m;
    arrays.fnl = params.fnl;
    arrays.seed = params.seed;
  }
  std::vector<MeshArray> meshes;
  for (std::size_t k = 0; k < deltas.size(); ++k)
    meshes.push_back(mesh_array_on(deltas[k], box, redshift, "delta[" + std::to_string(k) + "]", comm));
  return compute([&] {
    std::vector<MemoryInput> inputs;
    for (const ParticleArrays& arrays : particles) inputs.push_back({particles_from_arrays(arrays, comm), nullptr});
    for (const MeshArray& mesh : meshes) inputs.push_back({ParticleInput(), &mesh});
    return measure_memory_inputs(std::move(inputs), params, comm);
  });
}

// `bispec theory ACTION --name=value ...` on the command line's parser, checks and writer, on `comm`
// (None: this process alone).
void theory(const std::string& action, const Options& options, const py::object& comm_object) {
  std::vector<std::string> args = {action};
  for (const auto& [name, value] : options) args.push_back("--" + name + "=" + value);
  const TheoryParams params = parse_theory_args(args);
  params.validate();
  // Without a communicator each process computes the whole table alone, into its own file: under
  // mpirun, ranks that the caller did not group would otherwise wait for one another, and only
  // rank 0 would write.
  const MPI_Comm comm = comm_object.is_none() ? MPI_COMM_SELF : to_comm(comm_object);
  std::lock_guard<std::mutex> lock(compute_mutex());
  py::gil_scoped_release release;
  run_theory(params, comm);
}

// "measurement" or "combined", from the root attributes a combined file alone has.
std::string file_kind(const std::string& path) {
  h5::silence_error_printing();
  const h5::Id file = h5::open_file(path);
  return h5::has_attribute(file.get(), "n_realizations") ? "combined" : "measurement";
}

}  // namespace

}  // namespace bispec

PYBIND11_MODULE(_bispec, m) {
  using namespace bispec;
  m.doc() = "Native part of the bispec package (use `import bispec`).";
  m.attr("version") = version_string;

  start_runtime();
  py::module_::import("atexit").attr("register")(py::cpp_function([] { stop_runtime(); }));

  // Every error of the library is one line naming the option or file: a ValueError with that line.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(PyExc_ValueError, e.message().c_str());
    }
  });

  py::class_<Measurement>(m, "Measurement")
      .def_property_readonly("power", [](const Measurement& x) { return power_dict(x.power()); })
      .def_property_readonly("bispectrum",
                             [](const Measurement& x) { return bispectrum_dict(x.bispectrum()); })
      .def_property_readonly("attrs", &measurement_attrs)
      .def_property_readonly("groups", &measurement_groups)
      .def_property_readonly("options",
                             [](const Measurement& x) {
                               py::dict d;
                               for (const auto& [name, value] : x.options) d[py::str(name)] = value;
                               return d;
                             })
      .def(
          "to_hdf5",
          [](const Measurement& x, const std::string& path, bool overwrite) {
            write_measurement_hdf5(x, path, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false)
      .def(
          "to_text",
          [](const Measurement& x, const std::string& path, bool overwrite) {
            write_measurement_text(x, path, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false);

  py::class_<CombinedMeasurement>(m, "CombinedMeasurement")
      .def_property_readonly("power",
                             [](const CombinedMeasurement& x) { return combined_power_columns(x.power); })
      .def_property_readonly(
          "bispectrum",
          [](const CombinedMeasurement& x) { return combined_bispectrum_columns(x.bispectrum); })
      .def_property_readonly("attrs", &combined_attrs)
      .def(
          "to_hdf5",
          [](const CombinedMeasurement& x, const std::string& path, bool overwrite) {
            write_combined_hdf5(x, path, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false);

  m.def("measure_positions", &measure_positions, py::arg("positions"), py::arg("weights"), py::arg("velocities"),
        py::arg("box"), py::arg("options"), py::arg("redshift"), py::arg("omega_m"), py::arg("comm"));
  m.def("measure_several", &measure_several, py::arg("positions"), py::arg("weights"), py::arg("velocities"),
        py::arg("deltas"), py::arg("box"), py::arg("options"), py::arg("redshift"), py::arg("omega_m"),
        py::arg("comm"));
  m.def("measure_delta", &measure_delta, py::arg("delta"), py::arg("box"), py::arg("options"),
        py::arg("redshift"), py::arg("comm"));
  py::class_<PaintedMesh>(m, "PaintedMesh")
      .def_property_readonly("ngrid", [](const PaintedMesh& x) { return static_cast<int>(x.plain.layout().n); })
      .def_property_readonly("box", [](const PaintedMesh& x) { return x.box; })
      .def_property_readonly("mas", [](const PaintedMesh& x) { return std::string(to_string(x.mas)); })
      .def_property_readonly("interlaced", &PaintedMesh::interlaced)
      .def_property_readonly("n_particles", [](const PaintedMesh& x) { return x.info.n_total; })
      .def_property_readonly("n_wrapped", [](const PaintedMesh& x) { return x.info.n_wrapped; })
      .def_property_readonly("weight_sums",
                             [](const PaintedMesh& x) {
                               return py::make_tuple(x.info.weights.w, x.info.weights.w2, x.info.weights.w3);
                             })
      .def_property_readonly("first_plane",
                             [](const PaintedMesh& x) { return static_cast<long>(x.plain.layout().local_0_start); })
      .def_property_readonly("planes", [](const PaintedMesh& x) { return static_cast<long>(x.plain.layout().local_n0); })
      .def_property_readonly("plain", [](py::object self) { return painted_view(self.cast<const PaintedMesh&>().plain, self); })
      .def_property_readonly("shifted", [](py::object self) -> py::object {
        const PaintedMesh& x = self.cast<const PaintedMesh&>();
        if (!x.shifted) return py::none();
        return painted_view(*x.shifted, self);
      });
  m.def("slab_layout", &slab_layout, py::arg("ngrid"), py::arg("comm"));
  m.def("paint", &paint, py::arg("positions"), py::arg("weights"), py::arg("box"), py::arg("options"),
        py::arg("comm"));
  m.def("measure_painted", &measure_painted_mesh, py::arg("mesh"), py::arg("options"), py::arg("comm"));
  m.def("measure_painted_several", &measure_painted_several, py::arg("meshes"), py::arg("options"),
        py::arg("comm"));
  m.def("theory", &theory, py::arg("action"), py::arg("options"), py::arg("comm"));
  m.def("file_kind", &file_kind, py::arg("path"));
  m.def("read_measurement", &read_measurement_hdf5, py::arg("path"));
  m.def("read_combined", &read_combined_hdf5, py::arg("path"));
  m.def("measure_help", &measure_options_help);
  m.def("theory_help",
        [](const std::string& action) { return theory_options_help(parse_theory_action(action)); });
}
