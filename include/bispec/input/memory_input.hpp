#pragma once
// Inputs already in memory (the Python module's numpy arrays, or any caller of the library): this
// rank's particles, or a whole mesh. They enter the pipeline where a file reader would hand over its
// data, with the same checks: wrapping into the box and weights (docs/conventions.md: Mass assignment and
// Estimators), finite values.
#include <mpi.h>

#include <cstddef>
#include <optional>
#include <string>

#include "bispec/grid/slab_field.hpp"
#include "bispec/input/particles.hpp"

namespace bispec {

// Particle positions in Mpc/h, x y z per particle (row-major (count, 3)), in float or double: exactly
// one of `pos` and `pos_single` is set. `weights` (or `weights_single`), when set, hold one weight per
// particle (the Gadget reader's per-particle masses). `label` names the input in messages and in the
// output's `input` attribute.
struct ParticleArrays {
  const double* pos = nullptr;
  const float* pos_single = nullptr;
  std::size_t count = 0;  // on this rank
  const double* weights = nullptr;
  const float* weights_single = nullptr;
  // Optional, for --rsd-axis: velocities x y z per particle in km/s in Gadget's convention u =
  // a^{1/2} dx/dt (docs/conventions.md: Redshift space), float or double (at most one set).
  const double* velocities = nullptr;
  const float* velocities_single = nullptr;
  double box = 0;  // Mpc/h, > 0
  double redshift = 0;
  // Omega_m of the flat cosmology whose H(a) converts velocities to redshift-space shifts (a
  // snapshot header's Omega0); unset: the default cosmology.
  std::optional<double> omega_m;
  std::optional<double> fnl;
  std::optional<long long> seed;
  std::string label = "positions";
};

// Collective. This rank's particles as a file reader would give them: positions converted to double
// and wrapped into [0, box), totals over the ranks, the weight sums Σw, Σw², Σw³ (equal weights are
// dropped), the velocities as given. Throws the same Error(label, ...) on every rank for a non-finite
// position or velocity, a negative or non-finite weight, a zero total weight or a non-positive box.
ParticleInput particles_from_arrays(const ParticleArrays& arrays, MPI_Comm comm);

// A whole ngrid^3 mesh in C order (float or double: exactly one of `values`, `values_single` set),
// the same on every rank; each rank takes its own x-planes. Or, with `planes` > 0, only the x-planes
// [first_plane, first_plane + planes) of the mesh, (planes, ngrid, ngrid) in C order: a rank's slab,
// which must hold the planes the rank owns.
struct MeshArray {
  const double* values = nullptr;
  const float* values_single = nullptr;
  int ngrid = 0;
  std::ptrdiff_t first_plane = 0;
  std::ptrdiff_t planes = 0;  // 0: the whole mesh
  double box = 0;  // Mpc/h, > 0
  double redshift = 0;
  std::optional<double> fnl;
  std::optional<long long> seed;
  std::string label = "delta";
};

// Collective, like read_mesh_slab: this rank's planes into the padded real layout of `field`
// (padding zeroed). A non-finite value is an Error(label, ...) on every rank.
void copy_mesh_slab(const MeshArray& mesh, SlabField<double>& field, MPI_Comm comm);

}  // namespace bispec
