#pragma once
// A double-precision Gadget HDF5 snapshot STEM.hdf5 of particles every rank holds (rank 0 writes
// them), with a flat ΛCDM cosmology in its Header (Omega0 = omega_m): what the redshift-space tests
// measure. `vel` (u in km/s) may be empty.
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bispec/io/gadget_hdf5_writer.hpp"

namespace bispec::testing {

inline void write_root_snapshot(const std::string& stem, double box, double redshift, double omega_m,
                                const std::vector<double>& pos, const std::vector<float>& vel,
                                MPI_Comm comm) {
  GadgetHdf5WriteSpec spec;
  spec.box = box;
  spec.redshift = redshift;
  spec.double_precision = true;
  spec.omega0 = omega_m;
  spec.omega_lambda = 1 - omega_m;
  spec.hubble_param = 0.7;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool root = rank == 0;
  write_gadget_hdf5_parallel(stem, spec, root ? pos : std::vector<double>{},
                             root ? vel : std::vector<float>{},
                             root ? 0 : static_cast<std::uint64_t>(pos.size() / 3), comm);
}

}  // namespace bispec::testing
