#pragma once
// The paper's five sets of triangle shapes (paper §4, docs/conventions.md: Realization suites) picked out of
// one measurement or a combined suite, and their text tables.
#include <string>
#include <utility>
#include <vector>

#include "bispec/combine/combined.hpp"
#include "bispec/estimate/measurement.hpp"

namespace bispec {

// What the selection reads: the triangle rows and the binning of a measurement or a combined file.
// Holds references; build it from the file's struct where it is used (the struct must outlive it).
struct ShapeSetSource {
  const TriangleRows& triangles;
  const std::vector<double>& k_lo;  // P bins (h/Mpc); the bispectrum bins are the first of them
  const std::vector<double>& k_hi;
  double box_size, dk, kmin, kmax;  // as in docs/conventions.md: Output file

  ShapeSetSource(const CombinedMeasurement& c);  // NOLINT(google-explicit-constructor): either file will do
  ShapeSetSource(const Measurement& m);          // NOLINT(google-explicit-constructor)
};

struct ShapeSet {
  std::string name;               // file tag: equilateral, isosceles, squeezed, generic1, generic2, ...
  std::string description;        // one line for the table header
  std::string x_column;           // the column to plot against: k1_eff, k2_eff or theta_eff_over_pi
  std::vector<std::size_t> rows;  // bispectrum rows of the measurement, in table order
  bool generic = false;
  // Generic only: the requested sides (h/Mpc), the effective angle θ between the two legs of each row
  // (parallel to rows), and why the rows' θ cover the range they do.
  double k1 = 0, k2 = 0;
  std::vector<double> theta;
  std::string theta_range;
  std::string why_empty;  // set when rows is empty
};

// B(k,k,k): rows with i1 = i2 = i3, by k.
ShapeSet equilateral_set(const ShapeSetSource& c);
// B(2k,2k,k): rows whose two larger sides share a bin whose centre is twice the centre of the
// smallest side's bin (|c2 − 2 c1| < 1e-6 Δk), by k. Decided from centres, not indices: with the
// default kmin = Δk/2 centres are (b+1)Δk and these are the bins {b, 2b+1, 2b+1}; with another
// kmin no centre need be twice another and the set may be empty.
ShapeSet isosceles_set(const ShapeSetSource& c);
// B(Δk,k,k): rows {0, b, b} (the first bin and two equal sides), by k, starting with b = 0.
ShapeSet squeezed_set(const ShapeSetSource& c);
// B(k1,k2,θ): every row holding bin(k1) and bin(k2) as two distinct legs (the same bin twice when
// both map to it), bin(K) being the bispectrum bin whose [k_lo, k_hi) holds K; ordered by the
// effective angle θ between those legs, cos θ = (k3e² − k1e² − k2e²)/(2 k1e k2e) from the effective
// sides, k3e the remaining leg.
ShapeSet generic_set(const ShapeSetSource& c, double k1, double k2, const std::string& name);

// The paper's two generic pairs (h/Mpc): k1 = 0.094 with k2 = 1.5 k1, and k1 = 0.14 with k2 = 0.15.
std::vector<std::pair<double, double>> paper_generic_pairs();
// Equilateral, isosceles, squeezed, then generic1, generic2, ... for `generic`, in that order.
std::vector<ShapeSet> shape_sets(const ShapeSetSource& c,
                                 const std::vector<std::pair<double, double>>& generic);

// OUT.NAME.txt beside OUT.h5 (OUT: `output` without a trailing .h5 or .hdf5).
std::string shape_set_path(const std::string& output, const std::string& name);
// `path` less a trailing .h5 or .hdf5.
std::string without_hdf5_extension(const std::string& path);
// Every table shape_sets() would name for `output`, in its order.
std::vector<std::string> shape_set_paths(const std::string& output,
                                         const std::vector<std::pair<double, double>>& generic);

// Writes one set as a whitespace table with '#' lines (`# name = value` attributes of the file and
// the set, then `# columns: ...`) into `file_path`; errors name `report_path`. An empty set gets the
// header and a `# no rows: ...` line. The combined file's rows carry means and errors; a
// measurement's rows carry the columns of docs/conventions.md: Output file.
void write_shape_set_text(const CombinedMeasurement& c, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path);
void write_shape_set_text(const Measurement& m, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path);

}  // namespace bispec

namespace bispec {

// Root only: picks every set of `shape_sets(file, generic)` and writes each to
// shape_set_path(output, name), all under temporary names first and renamed together, so that a
// failure leaves none behind. Existing tables are refused unless `overwrite` (checked before any is
// written). Returns one log line per table ("wrote PATH (N rows)", with the reason when empty).
std::vector<std::string> write_shape_set_tables(const Measurement& m, const std::string& output,
                                                const std::vector<std::pair<double, double>>& generic,
                                                bool overwrite);
std::vector<std::string> write_shape_set_tables(const CombinedMeasurement& c, const std::string& output,
                                                const std::vector<std::pair<double, double>>& generic,
                                                bool overwrite);

}  // namespace bispec
