#pragma once
// A double-precision Gadget HDF5 snapshot STEM.hdf5 of particles every rank holds (rank 0 writes
// them), with a flat ΛCDM cosmology in its Header (Omega0 = omega_m): what the redshift-space tests
// measure, and the check of a measurement moved into redshift space. `vel` (u in km/s) may be empty.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bispec/estimate/measurement.hpp"
#include "bispec/output/gadget_hdf5_writer.hpp"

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

// A measurement moved into redshift space (`rsd`) against one of the positions moved by hand
// (`expected`): P, and P2 where both have it about one axis, within 1e-9 per bin, B within 1e-9
// (+ 1e-6); and P at least 5% from the real-space `real` in some bin, so that the test sees the
// displacement.
inline void expect_displaced_as_by_hand(const Measurement& rsd, const Measurement& expected, const Measurement& real) {
  ASSERT_EQ(rsd.power().size(), expected.power().size());
  const bool quadrupole = !power_multipole(rsd.power(), 2).empty() && !power_multipole(expected.power(), 2).empty() && rsd.los == expected.los;
  double change = 0;
  for (std::size_t b = 0; b < rsd.power().size(); ++b) {
    if (rsd.power().n_modes[b] == 0) continue;
    EXPECT_NEAR(rsd.power().P[b], expected.power().P[b], 1e-9 * std::abs(expected.power().P[b])) << "bin " << b;
    if (quadrupole) {
      EXPECT_NEAR(rsd.power().multipoles.at("P2")[b], expected.power().multipoles.at("P2")[b], 1e-9 * std::abs(expected.power().P[b])) << "bin " << b;
    }
    change = std::max(change, std::abs(rsd.power().P[b] / real.power().P[b] - 1));
  }
  EXPECT_GT(change, 0.05);
  ASSERT_EQ(rsd.bispectrum().size(), expected.bispectrum().size());
  for (std::size_t t = 0; t < rsd.bispectrum().size(); ++t)
    EXPECT_NEAR(rsd.bispectrum().B[t], expected.bispectrum().B[t], 1e-9 * std::abs(expected.bispectrum().B[t]) + 1e-6)
        << "triangle " << t;
}

}  // namespace bispec::testing
