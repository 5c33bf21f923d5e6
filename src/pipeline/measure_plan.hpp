#pragma once
// The plan of one estimate (docs/conventions.md: Shells, Triangles, Performance options): the mesh
// and its binning, the shell grid, the triangles, the geometry cache, the memory budget's shell
// groups and chunks, and the spectra to measure. Every stage of the estimate reads it; one input is
// the plan with one letter.
#include <mpi.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bispec/core/log.hpp"
#include "bispec/estimate/triangle_geometry.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/grid/slab_layout.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "bispec/pipeline/memory_estimate.hpp"
#include "bispec/shells/binning.hpp"
#include "measure_source.hpp"

namespace bispec {

struct MeasurePlan {
  int ngrid = 0;    // the mesh, N per side
  double box = 0;   // L in Mpc/h
  std::size_t n_inputs = 1;
  int n_fields = 1;  // distinct density fields (inputs of one file with one setting share theirs)
  // False with --no-bispectrum (docs/conventions.md: Power only): the power stage alone, no shell
  // grid, triangles, cache or shell groups, and no combinations.
  bool bispectrum = true;
  // The bispectra measured, by the inputs their legs come from ("AAB"); "AAA" alone for one input.
  std::vector<std::string> combinations;
  // The multipoles ell about the line of sight `los_axis` (docs/conventions.md: Redshift space), of
  // every power spectrum and every combination.
  std::vector<int> multipoles;
  int los_axis = 2;
  Precision precision = Precision::Single;

  Binning binning;  // on the mesh
  SlabLayout layout;
  // The shell stages' grid (docs/conventions.md: Shells): `reduced` when smaller than the mesh. Its
  // binning has the same shells and triangles and keys the geometry cache by its size.
  int shell_n = 0;
  bool reduced = false;
  Binning shell_binning;
  SlabLayout shell_layout;

  std::vector<Triangle> triangles;
  FftPlanning planning;
  std::string cache_file;                  // empty: no geometry cache
  std::optional<TriangleGeometry> cached;  // the counts and effective triangles, when cached
  ShellGroupPlan groups;
  std::uint64_t chunk_particles = 0;  // per rank per chunk of the streamed snapshots

  bool several() const { return n_inputs > 1; }
  // `before`, input k's letter and `after` when there are several inputs (the logs name them), else "".
  std::string input_label(std::size_t k, const std::string& before, const std::string& after = "") const;
};

// The letter of input k ('A', 'B', 'C').
char input_letter(std::size_t k);

// The letters of a combination ("AAB") as input indices.
std::array<int, 3> legs_of(const std::string& letters);

// The plan of the estimate of `sources` (read, on one mesh), logged: binning, shell grid, cache
// and memory. Collective (rank 0 decides the cache folder and reads the cache).
MeasurePlan plan_measurement(const std::vector<MeasureSource>& sources, const MeasureParams& params, const Log& log,
                             MPI_Comm comm);

}  // namespace bispec
