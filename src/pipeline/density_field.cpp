#include "bispec/pipeline/density_field.hpp"

#include <fftw3.h>

#include <cmath>
#include <string>

#include "bispec/assign/interlace.hpp"
#include "bispec/assign/mass_assignment.hpp"
#include "bispec/assign/window.hpp"
#include "bispec/core/error.hpp"
#include "bispec/distribute/slab_exchange.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace bispec {

namespace {
SlabField<double> assigned_modes(const ParticleSet& particles, const SlabLayout& layout, double box,
                                 MassAssignment mas, double shift_cells, const std::vector<int>& owners,
                                 MPI_Comm comm) {
  SlabField<double> field(layout);
  const double total = assign_mass(particles, box, mas, shift_cells, field, owners, comm);
  to_density_contrast(field, total);
  forward_transform_normalised(field, comm);
  return field;
}
}  // namespace

SlabField<double> density_modes_from_particles(ParticleSet particles, const SlabLayout& layout, double box,
                                               const MeasureParams& params, const Log& log, MPI_Comm comm) {
  const std::vector<int> owners = plane_owners(layout, comm);
  StageTimer exchange(log, comm, "distribute");
  const ParticleSet local = exchange_to_slab_owners(std::move(particles), owners, box, comm);
  exchange.done();

  StageTimer assign(log, comm, "assign+fft");
  SlabField<double> delta = assigned_modes(local, layout, box, params.mas, 0.0, owners, comm);
  if (params.interlace) {
    const SlabField<double> shifted = assigned_modes(local, layout, box, params.mas, 0.5, owners, comm);
    combine_interlaced(delta, shifted);
  }
  if (params.deconvolve.value_or(true)) deconvolve_window(delta, params.mas);
  assign.done(std::string(to_string(params.mas)) + (params.interlace ? ", interlaced" : ""));
  return delta;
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
