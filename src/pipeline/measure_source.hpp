#pragma once
// The read stage of `bispec measure`: each input as the source the estimator takes, a mesh to read
// slab by slab or this rank's particles, with the metadata the output records.
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bispec/core/log.hpp"
#include "bispec/core/provenance.hpp"
#include "bispec/input/memory_input.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/input/particle_stream.hpp"
#include "bispec/input/particles.hpp"
#include "bispec/math/primordial_templates.hpp"
#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "bispec/pipeline/redshift_space_positions.hpp"

namespace bispec {

// What the read stage hands the estimator for one input: a mesh to read slab by slab, or this
// rank's particles.
struct MeasureSource {
  MeasureParams params;  // this input's settings (MeasureParams::for_input)
  bool is_mesh = false;
  MeshInfo mesh;
  const MeshArray* mesh_array = nullptr;  // a mesh in memory instead of `mesh`
  // Particles already assigned (paint_particles): their deposits instead of `particles`.
  const PaintedMesh* painted = nullptr;
  ParticleInput particles;
  // A snapshot read in chunks with the assignment (its info is in particles.info, completed by
  // the read); null for particles read whole (catalogues, particles in memory).
  std::shared_ptr<ParticleStream> stream;
  int ngrid = 0;
  double box = 0;
  bool lattice = false;
  bool catalog = false;  // objects of a catalogue (haloes, galaxies), not a snapshot's particles
  WeightSums weights;
  std::uint64_t n_particles = 0;
  double redshift = 0;
  std::optional<double> fnl;
  PrimordialTemplate fnl_template = PrimordialTemplate::local;
  std::optional<long long> seed;
  FieldProvenance provenance;
  // Inputs that name the same file are one tracer (they share their objects, and so their shot
  // noise); with the same settings as well they are one density field, built once.
  int tracer = 0, field = 0;
};

// Every input file of `params` (A, then --input2, --input3), each with its tracer and field: an
// input of the same file with the same settings shares the field of the first, not read again.
// Collective.
std::vector<MeasureSource> read_sources(const MeasureParams& params, const Log& log, MPI_Comm comm);

// The source of particles in memory: their metadata from `particles.info` (`params.box` still
// overrides the box), moved into redshift space with --rsd-axis. Collective.
MeasureSource particle_source(ParticleInput particles, const MeasureParams& params, const Log& log, MPI_Comm comm);

// The source of a whole mesh in memory: its metadata from `mesh` (`params.box` still overrides the box).
MeasureSource mesh_source(const MeshArray& mesh, const MeasureParams& params);

// The source of particles painted in memory: their metadata (and shot noise) from the mesh, its
// scheme, interlacing, grid and box those of `params` (an Error naming the one that differs).
MeasureSource painted_source(const PaintedMesh& mesh, const MeasureParams& params);

// The particle half of the read stage's bookkeeping, shared by files and particles in memory.
void take_particle_info(MeasureSource& source);

// --rsd-axis (docs/conventions.md: Redshift space): the shift along the axis per km/s of u,
// v_pec / (a H(a)) with H from the header's Omega0 where it has one (flat), else the default
// cosmology, logged with `wrapped` (what crossed the box's edge, or how it is counted).
RedshiftSpaceShift redshift_space_shift(const MeasureSource& source, const Log& log, const std::string& wrapped);

// --rsd-axis: this rank's particles moved along the axis by v_pec / (a H(a)), the velocities then
// dropped. A streamed snapshot is moved chunk by chunk as it is read (density_modes_from_stream).
// Collective (a rank without velocities for its particles fails every rank).
void move_to_redshift_space(MeasureSource& source, const Log& log, MPI_Comm comm);

// Every input on one mesh of one box: the box sides must agree, and so must the sizes of meshes;
// particle inputs take the grid of the first input (a mesh's when --ngrid is not given).
void on_one_mesh(std::vector<MeasureSource>& sources);

}  // namespace bispec
