#pragma once
// `bispec combine` (docs/conventions.md: Realization suites): read the member files, combine them, write OUT.h5 and the shape-set
// tables.
#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

#include "bispec/combine/combined.hpp"

namespace bispec {

struct CombineParams {
  std::vector<std::string> inputs;  // `bispec measure` result files (positional FILE...)
  std::string output;               // OUT.h5
  bool overwrite = false;
  bool quiet = false;
  bool tables = true;  // OUT.equilateral.txt, ... beside OUT.h5
  // --generic K1,K2 pairs in h/Mpc; empty: the paper's two (paper_generic_pairs()).
  std::vector<std::pair<double, double>> generic;
  std::string config_file;

  // Required options, ranges, and the file rules of docs/conventions.md: Command line for every output (existing outputs need
  // --overwrite; no output may be one of the inputs). Throws Error naming the option or file.
  void validate() const;
  // The generic pairs in use.
  std::vector<std::pair<double, double>> generic_pairs() const;
  // OUT.h5, then the tables (if any), in the order they are written.
  std::vector<std::string> output_files() const;
};

// Collective. Rank 0 reads, combines and writes; the others wait; an error is raised on every rank.
// Returns the combined measurement on rank 0 (an empty one elsewhere).
CombinedMeasurement run_combine(const CombineParams& params, MPI_Comm comm);

}  // namespace bispec
