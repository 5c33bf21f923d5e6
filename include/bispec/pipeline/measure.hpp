#pragma once
// `bispec measure`: read → distribute → assign → FFT → shells → triangle sums → write.
#include <mpi.h>

#include <vector>

#include "bispec/pipeline/density_field.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "bispec/estimate/measurement.hpp"
#include "bispec/input/memory_input.hpp"
#include "bispec/input/particles.hpp"

namespace bispec {

// Runs the whole measurement on `comm` and writes the outputs named in `params` (root rank).
// Collective; throws bispec::Error on every rank for bad input.
Measurement run_measure(const MeasureParams& params, MPI_Comm comm);

// The same for particles already in memory (this rank's share, in Mpc/h, wrapped into [0, box)), such
// as `bispec suite` hands over from `bispec ics`: the read stage is skipped, `params.input` only labels
// the output, and the metadata (box, redshift, lattice flag, fnl, seed) come from `particles.info`
// (`params.box`, `--fnl`, `--seed` still override them). Collective.
Measurement measure_particles(ParticleInput particles, const MeasureParams& params, MPI_Comm comm);

// The same for a whole mesh in memory (the same array on every rank), as from a mesh file: the
// metadata come from `mesh` (`params.box` still overrides the box), `params.ngrid` must be 0 or the
// mesh's N. Collective.
Measurement measure_mesh(const MeshArray& mesh, const MeasureParams& params, MPI_Comm comm);

// The same for particles painted already (paint_particles on `comm`, or a communicator with the same
// slabs): the mesh is not assigned again and is left as it is; the result is measure_particles' on
// the same particles with the mesh's scheme and interlacing, which `params` must repeat, to the bit.
// Collective; throws the same Error on every rank when a rank's slab is not the plan's.
Measurement measure_painted(const PaintedMesh& mesh, const MeasureParams& params, MPI_Comm comm);

// One input in memory: this rank's particles, or (when `mesh` is set) a whole mesh, or (when
// `painted` is set) particles painted already, measured as measure_painted does.
struct MemoryInput {
  ParticleInput particles;
  const MeshArray* mesh = nullptr;
  const PaintedMesh* painted = nullptr;
};

// The cross-spectra of two or three inputs in memory, as `run_measure` with --input2 (and
// --input3) on files: `params.input` and `params.more_inputs[k].input` label the inputs A, B, C
// (one per element of `inputs`, in that order), the other per-input settings (--mas2 ...) apply as
// for files. Each input is its own tracer (no shared shot noise). For one input, measure_particles
// and measure_mesh do the same. Collective.
Measurement measure_memory_inputs(std::vector<MemoryInput> inputs, const MeasureParams& params, MPI_Comm comm);

}  // namespace bispec
