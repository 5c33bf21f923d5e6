#include "bispec/pipeline/density_field.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "bispec/assign/interlace.hpp"
#include "bispec/assign/mass_assignment.hpp"
#include "bispec/assign/window.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/distribute/slab_exchange.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace bispec {

namespace {
// This rank's planes of δ of a deposit of `particles` (on their slab owners), shifted by shift_cells.
SlabField<double> assigned_contrast(const ParticleSet& particles, const SlabLayout& layout, double box,
                                    MassAssignment mas, double shift_cells, const std::vector<int>& owners,
                                    MPI_Comm comm) {
  SlabField<double> field(layout);
  const double total = assign_mass(particles, box, mas, shift_cells, field, owners, comm);
  to_density_contrast(field, total);
  return field;
}

// The modes of the deposits, transformed in place: the plain one, interlaced with the shifted one,
// and deconvolved unless params.deconvolve is false.
SlabField<double> painted_modes(SlabField<double> delta, std::optional<SlabField<double>> shifted,
                                const MeasureParams& params, MassAssignment mas, MPI_Comm comm) {
  forward_transform_normalised(delta, comm);
  if (shifted) {
    forward_transform_normalised(*shifted, comm);
    combine_interlaced(delta, *shifted);
  }
  if (params.deconvolve.value_or(true)) deconvolve_window(delta, mas);
  return delta;
}

// The assignment's part of a stage's log line: "cic" or "tsc, interlaced".
std::string assignment_label(MassAssignment mas, bool interlaced) {
  return std::string(to_string(mas)) + (interlaced ? ", interlaced" : "");
}

SlabField<double> copy_of(const SlabField<double>& field) {
  SlabField<double> copy(field.layout());
  std::copy(field.real(), field.real() + field.size(), copy.real());
  return copy;
}
}  // namespace

PaintedMesh paint_particles(ParticleSet particles, const SnapshotInfo& info, const SlabLayout& layout, double box,
                            MassAssignment mas, bool interlace, const Log& log, MPI_Comm comm) {
  const std::vector<int> owners = plane_owners(layout, comm);
  StageTimer exchange(log, comm, "distribute");
  const ParticleSet local = exchange_to_slab_owners(std::move(particles), owners, box, comm);
  exchange.done();

  StageTimer assign(log, comm, "assign");
  PaintedMesh mesh(layout);
  mesh.plain = assigned_contrast(local, layout, box, mas, 0.0, owners, comm);
  if (interlace) mesh.shifted = assigned_contrast(local, layout, box, mas, 0.5, owners, comm);
  mesh.mas = mas;
  mesh.box = box;
  mesh.info = info;
  assign.done(assignment_label(mas, interlace));
  return mesh;
}

SlabField<double> density_modes_from_particles(ParticleSet particles, const SlabLayout& layout, double box,
                                               const MeasureParams& params, const Log& log, MPI_Comm comm) {
  PaintedMesh mesh = paint_particles(std::move(particles), SnapshotInfo(), layout, box, params.mas,
                                     params.interlace, log, comm);
  StageTimer fft(log, comm, "fft");
  SlabField<double> delta = painted_modes(std::move(mesh.plain), std::move(mesh.shifted), params, params.mas, comm);
  fft.done(assignment_label(params.mas, params.interlace));
  return delta;
}

SlabField<double> density_modes_from_painted(const PaintedMesh& mesh, const MeasureParams& params, const Log& log,
                                             MPI_Comm comm) {
  StageTimer fft(log, comm, "copy painted mesh+fft");
  std::optional<SlabField<double>> shifted;
  if (mesh.shifted) shifted = copy_of(*mesh.shifted);
  SlabField<double> delta = painted_modes(copy_of(mesh.plain), std::move(shifted), params, mesh.mas, comm);
  fft.done(assignment_label(mesh.mas, mesh.interlaced()));
  return delta;
}

namespace {

// Read, exchange and deposit times of one rank, summed over the chunks, and the particles the
// redshift-space shift took across the box's edge.
struct StreamSeconds {
  double read = 0, exchange = 0, deposit = 0;
  std::uint64_t redshift_space_wrapped = 0;
};

// Every rank takes part in the same number of rounds (the largest share's chunk count, agreed in
// one reduction), reading nothing once its own share is done, because each round's exchange is
// collective. A read error on any rank is every rank's, in the round it happens.
template <class Real>
std::uint64_t stream_chunks(ParticleStream& stream, std::uint64_t chunk, std::vector<MeshDeposit*> deposits,
                            const std::vector<int>& owners, double box, const RedshiftSpaceShift* rsd,
                            MPI_Comm comm, StreamSeconds& seconds) {
  const std::uint64_t local = stream.local_count();
  unsigned long long rounds = (local + chunk - 1) / chunk;
  MPI_Allreduce(MPI_IN_PLACE, &rounds, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
  BasicParticleSet<Real> particles;  // one chunk, its storage reused from round to round
  for (unsigned long long round = 0; round < rounds; ++round) {
    const std::uint64_t begin = std::min<std::uint64_t>(local, round * chunk);
    const std::uint64_t count = std::min<std::uint64_t>(chunk, local - begin);
    double t = MPI_Wtime();
    collective_try(comm, [&] { stream.read(begin, count, particles); });
    if (rsd) {
      // Into redshift space before the exchange; the velocities are freed, not sent.
      seconds.redshift_space_wrapped += shift_to_redshift_space(
          particles.pos.data(), particles.vel.data(), particles.size(), rsd->axis, rsd->per_velocity, box);
      std::vector<Real>().swap(particles.vel);
      std::vector<std::uint64_t>().swap(particles.id);
    }
    seconds.read += MPI_Wtime() - t;
    t = MPI_Wtime();
    particles = exchange_to_slab_owners(std::move(particles), owners, box, comm);
    seconds.exchange += MPI_Wtime() - t;
    t = MPI_Wtime();
    for (MeshDeposit* deposit : deposits) deposit->add(particles);
    seconds.deposit += MPI_Wtime() - t;
  }
  return rounds;
}

}  // namespace

SlabField<double> density_modes_from_stream(ParticleStream& stream, std::uint64_t chunk_particles,
                                            const SlabLayout& layout, double box, const MeasureParams& params,
                                            const Log& log, MPI_Comm comm, StreamedRead& read,
                                            const RedshiftSpaceShift* rsd) {
  if (chunk_particles == 0) throw Error("particle stream", "a chunk must hold at least one particle");
  stream.rewind();
  const std::vector<int> owners = plane_owners(layout, comm);
  StageTimer timer(log, comm, "read+distribute+assign");
  // Both meshes receive every chunk: the plain one and, interlacing, the one shifted by H/2.
  SlabField<double> delta(layout);
  std::optional<SlabField<double>> shifted;
  if (params.interlace) shifted.emplace(layout);
  MeshDeposit plain(delta, box, params.mas, 0.0, owners, comm);
  std::optional<MeshDeposit> half;
  if (shifted) half.emplace(*shifted, box, params.mas, 0.5, owners, comm);
  std::vector<MeshDeposit*> deposits = {&plain};
  if (half) deposits.push_back(&*half);
  StreamSeconds seconds;
  const std::uint64_t rounds =
      stream.float_positions()
          ? stream_chunks<float>(stream, chunk_particles, deposits, owners, box, rsd, comm, seconds)
          : stream_chunks<double>(stream, chunk_particles, deposits, owners, box, rsd, comm, seconds);
  read.info = stream.finish(comm);
  read.chunks = rounds;
  read.redshift_space_wrapped = seconds.redshift_space_wrapped;
  MPI_Allreduce(MPI_IN_PLACE, &read.redshift_space_wrapped, 1, MPI_UINT64_T, MPI_SUM, comm);
  const SnapshotInfo& info = read.info;
  const double total = plain.finish();
  const double total_shifted = half ? half->finish() : 0.0;
  double slowest[3] = {seconds.read, seconds.exchange, seconds.deposit};
  MPI_Allreduce(MPI_IN_PLACE, slowest, 3, MPI_DOUBLE, MPI_MAX, comm);
  {
    std::ostringstream detail;
    detail << info.n_total << " particles in " << rounds << " chunk(s) of up to " << chunk_particles
           << " per rank, positions in " << (stream.float_positions() ? "float" : "double") << "; read "
           << short_number(slowest[0], 3) << " s, distribute " << short_number(slowest[1], 3) << " s, deposit "
           << short_number(slowest[2], 3) << " s (slowest rank)";
    if (rsd)
      detail << "; each chunk moved into redshift space along " << axis_name(rsd->axis) << ", "
             << read.redshift_space_wrapped << " particles wrapped";
    timer.done(detail.str());
  }

  StageTimer fft(log, comm, "fft");
  to_density_contrast(delta, total);
  if (shifted) to_density_contrast(*shifted, total_shifted);
  SlabField<double> modes = painted_modes(std::move(delta), std::move(shifted), params, params.mas, comm);
  fft.done(assignment_label(params.mas, params.interlace));
  return modes;
}

namespace {
// A mesh's values (this rank's planes of `field`) to δ_k: ρ → δ = ρ/ρ̄ − 1 with ρ̄ the mesh mean if the
// mesh holds densities, then the transform and (if asked) the window deconvolution.
void mesh_to_modes(SlabField<double>& field, const std::string& source, const MeasureParams& params,
                   MPI_Comm comm) {
  const SlabLayout& layout = field.layout();
  if (params.mesh_kind == MeshKind::Density) {
    double local_sum = 0;
    for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl)
      for (std::ptrdiff_t y = 0; y < layout.n; ++y)
        for (std::ptrdiff_t z = 0; z < layout.n; ++z) local_sum += field.real()[layout.real_index(xl, y, z)];
    double total = 0;
    MPI_Allreduce(&local_sum, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
    if (!(total > 0)) throw Error(source, "density mesh has a non-positive mean; is it a contrast (--mesh-kind delta)?");
    to_density_contrast(field, total);
  }
  forward_transform_normalised(field, comm);
  if (params.deconvolve.value_or(false)) deconvolve_window(field, params.mas);
}
}  // namespace

SlabField<double> density_modes_from_mesh(const MeshInfo& mesh, const SlabLayout& layout,
                                          const MeasureParams& params, const Log& log, MPI_Comm comm) {
  StageTimer timer(log, comm, "read mesh+fft");
  SlabField<double> field(layout);
  read_mesh_slab(mesh, field, comm);
  mesh_to_modes(field, mesh.path, params, comm);
  timer.done();
  return field;
}

SlabField<double> density_modes_from_array(const MeshArray& mesh, const SlabLayout& layout,
                                           const MeasureParams& params, const Log& log, MPI_Comm comm) {
  StageTimer timer(log, comm, "copy mesh+fft");
  SlabField<double> field(layout);
  copy_mesh_slab(mesh, field, comm);
  mesh_to_modes(field, mesh.label, params, comm);
  timer.done();
  return field;
}

}  // namespace bispec
