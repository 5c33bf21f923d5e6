#pragma once
// The paper's five sets of triangle shapes (paper §4, docs/conventions.md: Realization suites) picked out of a combined suite, and
// their text tables.
#include <string>
#include <utility>
#include <vector>

#include "bispec/combine/combined.hpp"

namespace bispec {

struct ShapeSet {
  std::string name;               // file tag: equilateral, isosceles, squeezed, generic1, generic2, ...
  std::string description;        // one line for the table header
  std::vector<std::size_t> rows;  // bispectrum rows of the combined measurement, in table order
  bool generic = false;
  std::vector<double> theta;  // generic only, parallel to rows: effective angle between the legs
  std::string why_empty;      // set when rows is empty
};

// B(k,k,k): rows with i1 = i2 = i3, by k.
ShapeSet equilateral_set(const CombinedMeasurement& c);
// B(2k,2k,k): rows whose two larger sides share a bin whose centre is twice the centre of the
// smallest side's bin (|c2 − 2 c1| < 1e-6 Δk), by k. Decided from centres, not indices: with the
// default kmin = Δk/2 centres are (b+1)Δk and these are the bins {b, 2b+1, 2b+1}; with another
// kmin no centre need be twice another and the set may be empty.
ShapeSet isosceles_set(const CombinedMeasurement& c);
// B(Δk,k,k): rows {0, b, b} (the first bin and two equal sides), by k, starting with b = 0.
ShapeSet squeezed_set(const CombinedMeasurement& c);
// B(k1,k2,θ): every row holding bin(k1) and bin(k2) as two distinct legs (the same bin twice when
// both map to it), bin(K) being the bispectrum bin whose [k_lo, k_hi) holds K; ordered by the
// effective angle θ between those legs, cos θ = (k3e² − k1e² − k2e²)/(2 k1e k2e) from the effective
// sides, k3e the remaining leg.
ShapeSet generic_set(const CombinedMeasurement& c, double k1, double k2, const std::string& name);

// The paper's two generic pairs (h/Mpc): k1 = 0.094 with k2 = 1.5 k1, and k1 = 0.14 with k2 = 0.15.
std::vector<std::pair<double, double>> paper_generic_pairs();
// Equilateral, isosceles, squeezed, then generic1, generic2, ... for `generic`, in that order.
std::vector<ShapeSet> shape_sets(const CombinedMeasurement& c,
                                 const std::vector<std::pair<double, double>>& generic);

// OUT.NAME.txt beside OUT.h5 (OUT: `output` without a trailing .h5 or .hdf5).
std::string shape_set_path(const std::string& output, const std::string& name);

// Writes one set as a whitespace table with '#' lines (the suite's attributes, the set, and
// `# columns: ...`) into `file_path`; errors name `report_path`. An empty set gets the header and a
// `# no rows: ...` line.
void write_shape_set_text(const CombinedMeasurement& c, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path);

}  // namespace bispec
