#pragma once
// `bispec measure`: read → distribute → assign → FFT → shells → triangle sums → write.
#include <mpi.h>

#include "bispec/core/measure_params.hpp"
#include "bispec/estimate/measurement.hpp"

namespace bispec {

// Runs the whole measurement on `comm` and writes the outputs named in `params` (root rank).
// Collective; throws bispec::Error on every rank for bad input.
Measurement run_measure(const MeasureParams& params, MPI_Comm comm);

}  // namespace bispec
