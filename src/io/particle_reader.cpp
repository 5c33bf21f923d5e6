#include "bispec/io/particle_reader.hpp"

#include "bispec/core/error.hpp"
#include "bispec/io/gadget_binary_reader.hpp"
#include "bispec/io/gadget_hdf5_reader.hpp"

namespace bispec {

ParticleInput read_particles(InputFormat format, const std::string& path, const ParticleReadOptions& options,
                             MPI_Comm comm) {
  switch (format) {
    case InputFormat::GadgetHdf5:
      return read_gadget_hdf5(path, options, comm);
    case InputFormat::Gadget:
      return read_gadget_binary(path, options, comm);
    case InputFormat::Auto:
    case InputFormat::MeshHdf5:
      break;
  }
  throw Error(path, std::string("format ") + to_string(format) +
                        " is not a particle snapshot format (particle formats: " +
                        to_string(InputFormat::GadgetHdf5) + ", " + to_string(InputFormat::Gadget) + ")");
}

}  // namespace bispec
