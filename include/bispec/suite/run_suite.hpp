#pragma once
// `bispec suite` (docs/conventions.md: Realization suites): for every member (realization × fNL) one initial field from
// `bispec ics`, moved by LPT to each redshift and measured in memory by the `bispec measure` pipeline;
// finished members are skipped on rerun; then, when every member is there, `bispec combine` per
// redshift and `bispec theory bispectrum --from` beside each combined file.
#include <mpi.h>

#include "bispec/suite/suite_params.hpp"

namespace bispec {

// Collective; errors on every rank.
void run_suite(const SuiteParams& params, MPI_Comm comm);

// The text of OUTPUT_DIR/README.txt: what every file of the results tree is.
std::string results_tree_readme(const SuiteParams& params);

}  // namespace bispec
