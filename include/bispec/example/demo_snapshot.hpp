#pragma once
// The built-in example input: a Zel'dovich-displaced lattice of NP^3 particles from a Gaussian field
// with a BBKS ΛCDM-like spectrum, written as a Gadget-4-layout HDF5 snapshot. It is a demonstration
// input for the README's first command, not a substitute for real initial conditions.
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace bispec {

struct DemoSnapshotSpec {
  int particles_per_side = 64;
  double box = 1000.0;        // Mpc/h
  double sigma8 = 0.81;
  double gamma = 0.195;       // BBKS shape Γ = Ω_m h
  double ns = 0.96;
  std::uint64_t seed = 1;
};

// BBKS (Bardeen et al. 1986) linear P(k) in (Mpc/h)^3 normalised to sigma8, k in h/Mpc.
double demo_linear_power(double k, const DemoSnapshotSpec& spec);

// Collective: builds the particles on the slab grid and writes `stem`.hdf5 from rank 0. Returns the
// files written (on rank 0; empty elsewhere).
std::vector<std::string> write_demo_snapshot(const std::string& stem, const DemoSnapshotSpec& spec, MPI_Comm comm);

}  // namespace bispec
