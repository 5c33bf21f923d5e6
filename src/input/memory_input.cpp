#include "bispec/input/memory_input.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "catalog_share.hpp"
#include "particle_share.hpp"

namespace bispec {

namespace {

template <class T>
void copy_values(const T* from, double* to, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) to[i] = static_cast<double>(from[i]);
}

}  // namespace

ParticleInput particles_from_arrays(const ParticleArrays& arrays, MPI_Comm comm) {
  const std::string& label = arrays.label;
  if (!(arrays.box > 0) || !std::isfinite(arrays.box))
    throw Error(label, "box must be a positive number of Mpc/h, got " + std::to_string(arrays.box));
  ParticleInput input;
  SnapshotInfo& info = input.info;
  info.path = label;
  info.box = arrays.box;
  info.redshift = arrays.redshift;
  info.fnl = arrays.fnl;
  info.seed = arrays.seed;
  const auto local = static_cast<std::uint64_t>(arrays.count);
  MPI_Allreduce(&local, &info.n_total, 1, MPI_UINT64_T, MPI_SUM, comm);

  info.omega0 = arrays.omega_m;
  const bool weighted = arrays.weights || arrays.weights_single;
  const bool moving = arrays.velocities || arrays.velocities_single;
  info.has_velocities = moving;
  std::uint64_t wrapped = 0;
  collective_try(comm, [&] {
    ParticleSet& particles = input.particles;
    size_for_reading(particles, arrays.count, weighted, moving, /*with_ids=*/false);
    if (arrays.pos)
      copy_values(arrays.pos, particles.pos.data(), 3 * arrays.count);
    else
      copy_values(arrays.pos_single, particles.pos.data(), 3 * arrays.count);
    const auto row = [](std::uint64_t i) { return "of particle " + std::to_string(i); };
    wrapped = detail::to_box_coordinates(particles.pos.data(), arrays.count, 1.0, arrays.box, label, row);
    if (moving) {
      if (arrays.velocities)
        copy_values(arrays.velocities, particles.vel.data(), 3 * arrays.count);
      else
        copy_values(arrays.velocities_single, particles.vel.data(), 3 * arrays.count);
      detail::velocities_to_u(particles.vel.data(), arrays.count, 1.0, label + " velocities", row);
    }
    if (!weighted) return;
    if (arrays.weights)
      copy_values(arrays.weights, particles.mass.data(), arrays.count);
    else
      copy_values(arrays.weights_single, particles.mass.data(), arrays.count);
    detail::check_masses(particles.mass.data(), arrays.count, label + " weights", row);
  });
  detail::finish_particle_input(input, weighted, wrapped, label, comm);
  return input;
}

void copy_mesh_slab(const MeshArray& mesh, SlabField<double>& field, MPI_Comm comm) {
  const SlabLayout& layout = field.layout();
  collective_try(comm, [&] {
    if (layout.n != mesh.ngrid)
      throw Error(mesh.label, "mesh has N = " + std::to_string(mesh.ngrid) +
                                  " but the grid has N = " + std::to_string(layout.n));
    const std::ptrdiff_t held = mesh.planes > 0 ? mesh.planes : layout.n;
    const std::ptrdiff_t from = mesh.planes > 0 ? mesh.first_plane : 0;
    if (layout.local_n0 > 0 && (layout.local_0_start < from || layout.local_0_start + layout.local_n0 > from + held))
      throw Error(mesh.label, "holds x-planes " + std::to_string(from) + ".." + std::to_string(from + held - 1) +
                                  " but this rank owns " + std::to_string(layout.local_0_start) + ".." +
                                  std::to_string(layout.local_0_start + layout.local_n0 - 1));
    const auto n = static_cast<std::size_t>(layout.n);
    double* values = field.real();
    for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
      for (std::ptrdiff_t y = 0; y < layout.n; ++y) {
        const std::size_t first =
            (static_cast<std::size_t>(layout.local_0_start + x - from) * n + static_cast<std::size_t>(y)) * n;
        double* row = values + layout.real_index(x, y, 0);
        if (mesh.values)
          copy_values(mesh.values + first, row, n);
        else
          copy_values(mesh.values_single + first, row, n);
        for (std::ptrdiff_t z = 0; z < layout.n; ++z)
          if (!std::isfinite(row[z]))
            throw Error(mesh.label, "non-finite value at (" + std::to_string(layout.local_0_start + x) + "," +
                                        std::to_string(y) + "," + std::to_string(z) + ")");
        for (std::ptrdiff_t z = layout.n; z < layout.nz_padded(); ++z) row[z] = 0;
      }
  });
}

}  // namespace bispec
