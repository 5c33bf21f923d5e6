#include <optional>
#include <string>
#include <utility>

#include "bispec/pipeline/density_field.hpp"
#include "measure_stages.hpp"

namespace bispec {

namespace {

// The density modes of one input: its snapshot streamed in chunks (the read then completes its
// metadata), its particles read whole, or its mesh.
SlabField<double> density_field(MeasureSource& s, const MeasurePlan& plan, const Log& log, MPI_Comm comm) {
  if (s.painted) return density_modes_from_painted(*s.painted, s.params, log, comm);
  if (!s.stream) {
    if (!s.is_mesh)
      return density_modes_from_particles(std::move(s.particles.particles), plan.layout, plan.box, s.params, log,
                                          comm);
    return s.mesh_array ? density_modes_from_array(*s.mesh_array, plan.layout, s.params, log, comm)
                        : density_modes_from_mesh(s.mesh, plan.layout, s.params, log, comm);
  }
  StreamedRead read;
  std::optional<RedshiftSpaceShift> rsd;
  if (s.params.rsd_axis) rsd = redshift_space_shift(s, log, "each chunk moved as it is read");
  SlabField<double> field = density_modes_from_stream(*s.stream, plan.chunk_particles, plan.layout, plan.box,
                                                      s.params, log, comm, read, rsd ? &*rsd : nullptr);
  s.particles.info = read.info;
  // The read completes the weights (and so the shot noise) of this input and of those that share
  // its field.
  take_particle_info(s);
  if (s.particles.info.n_wrapped > 0)
    log.info(std::to_string(s.particles.info.n_wrapped) + (s.catalog ? " objects" : " particles") +
             " wrapped into the box");
  return field;
}

}  // namespace

DensityFields density_fields(std::vector<MeasureSource>& sources, const MeasurePlan& plan, const Log& log,
                             MPI_Comm comm) {
  DensityFields fields;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    MeasureSource& s = sources[k];
    if (s.field != static_cast<int>(k)) continue;
    fields.fields.push_back(density_field(s, plan, log, comm));
    s.field = static_cast<int>(fields.fields.size()) - 1;
    for (std::size_t j = k + 1; j < sources.size(); ++j)
      if (sources[j].field == static_cast<int>(k)) {
        sources[j].field = s.field;
        sources[j].weights = s.weights;
      }
  }
  for (const MeasureSource& s : sources) fields.of_input.push_back(static_cast<std::size_t>(s.field));
  return fields;
}

}  // namespace bispec
