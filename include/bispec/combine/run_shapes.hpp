#pragma once
// `bispec shapes` (docs/conventions.md: Realization suites): the shape-set tables of one `measure` or
// `combine` output, without combining anything.
#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace bispec {

struct ShapesParams {
  std::string input;   // a `bispec measure` or `bispec combine` HDF5 file
  std::string output;  // STEM: tables STEM.equilateral.txt, ...; empty: the input without .h5/.hdf5
  bool overwrite = false;
  bool quiet = false;
  // --generic K1,K2 pairs in h/Mpc; empty: the paper's two (paper_generic_pairs()).
  std::vector<std::pair<double, double>> generic;
  std::string config_file;
  // --combination XYZ: the bispectrum_XYZ group of a measurement of several inputs (required for one).
  std::string combination;

  // Required options, ranges, and the file rules of docs/conventions.md: Command line for every table.
  void validate() const;
  std::vector<std::pair<double, double>> generic_pairs() const;
  // What shape_set_path() appends the set names to: --output, else the input without .h5/.hdf5 and,
  // with --combination XYZ, ".XYZ" after it.
  std::string stem() const;
  std::vector<std::string> output_files() const;
};

// Collective. Rank 0 reads the file (either kind, told apart by its attributes), picks the sets and
// writes the tables; errors are raised on every rank.
void run_shapes(const ShapesParams& params, MPI_Comm comm);

}  // namespace bispec
