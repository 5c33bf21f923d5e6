#pragma once
// The density contrast in Fourier space, δ_k with docs/conventions.md: Units and Fourier convention normalisation, on this rank's slab: from
// particles (distribute → assign → FFT → deconvolve, optionally interlaced) or from a mesh (a file, or
// an array in memory).
#include <mpi.h>

#include <optional>

#include "bispec/assign/mass_assignment_scheme.hpp"
#include "bispec/core/log.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/input/memory_input.hpp"
#include "bispec/input/mesh_hdf5.hpp"
#include "bispec/input/particle_stream.hpp"
#include "bispec/input/particles.hpp"
#include "bispec/pipeline/redshift_space_positions.hpp"

namespace bispec {

// Consumes `particles` (this rank's share, as read). Collective.
SlabField<double> density_modes_from_particles(ParticleSet particles, const SlabLayout& layout, double box,
                                               const MeasureParams& params, const Log& log, MPI_Comm comm);

// Particles assigned to the mesh and not yet transformed: this rank's planes of δ = ρ/ρ̄ − 1 of the
// deposit with `mas` and, interlacing, of the deposit shifted by H/2 (padded real layout, z padding
// 0), with the particles' metadata (`info`: their number and weight sums, and so the shot noise).
// density_modes_from_particles is paint_particles followed by the transform of painted_modes.
struct PaintedMesh {
  explicit PaintedMesh(const SlabLayout& layout) : plain(layout) {}
  SlabField<double> plain;
  std::optional<SlabField<double>> shifted;  // set when interlaced
  MassAssignment mas = MassAssignment::CIC;
  double box = 0;
  SnapshotInfo info;
  bool interlaced() const { return shifted.has_value(); }
};

// Sends `particles` (this rank's share, in [0, box)) to the slab owners and deposits them (and their
// shifted copy, with `interlace`). `info` is recorded as the mesh's metadata. Collective.
PaintedMesh paint_particles(ParticleSet particles, const SnapshotInfo& info, const SlabLayout& layout, double box,
                            MassAssignment mas, bool interlace, const Log& log, MPI_Comm comm);

// The density modes of a painted mesh, as density_modes_from_particles gives them for the same
// particles with the mesh's scheme and interlacing, to the bit: a copy of its slabs transformed,
// interlaced and deconvolved (unless params.deconvolve is false); the mesh is left as it is. Costs
// one slab more than the mesh, two when interlaced. Collective.
SlabField<double> density_modes_from_painted(const PaintedMesh& mesh, const MeasureParams& params, const Log& log,
                                             MPI_Comm comm);

// The same from a snapshot read in chunks of at most `chunk_particles` per rank (docs/conventions.md:
// Performance options, streamed particles): each chunk is read, sent to the slab owners and
// deposited into the mesh (and its interlaced twin) before the next is read, so that a rank holds
// its meshes and one chunk. `read` receives the snapshot's metadata completed by the read (wraps,
// weights) and the number of chunks (the same on every rank). The mesh equals that of
// density_modes_from_particles on the same particles up to the order of the deposit's sums.
// With `rsd` (the stream opened with velocities), each chunk is moved into redshift space before it
// is sent (docs/conventions.md: Redshift space) and its velocities dropped; `read` then counts the
// particles that crossed the box's edge. The stream is rewound first, so it may be read again.
// Collective; a read error on any rank throws the same Error on every rank.
struct StreamedRead {
  SnapshotInfo info;
  std::uint64_t chunks = 0;
  std::uint64_t redshift_space_wrapped = 0;  // over all ranks
};
SlabField<double> density_modes_from_stream(ParticleStream& stream, std::uint64_t chunk_particles,
                                            const SlabLayout& layout, double box, const MeasureParams& params,
                                            const Log& log, MPI_Comm comm, StreamedRead& read,
                                            const RedshiftSpaceShift* rsd = nullptr);

// Reads the mesh slab by slab. Collective.
SlabField<double> density_modes_from_mesh(const MeshInfo& mesh, const SlabLayout& layout,
                                          const MeasureParams& params, const Log& log, MPI_Comm comm);

// The same from a mesh in memory (each rank copies its planes). Collective.
SlabField<double> density_modes_from_array(const MeshArray& mesh, const SlabLayout& layout,
                                           const MeasureParams& params, const Log& log, MPI_Comm comm);

}  // namespace bispec
