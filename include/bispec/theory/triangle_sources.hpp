#pragma once
// Where `bispec theory bispectrum` takes its triangles from (docs/conventions.md: Theory): a whitespace table of sides
// (--triangles) or the effective triangles of a measurement (docs/conventions.md: Output file) or combined (docs/conventions.md: Realization suites) file (--from).
#include <optional>
#include <string>
#include <vector>

#include "bispec/math/primordial_templates.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/theory/tree_level.hpp"

namespace bispec {

// Three numbers k1 k2 k3 per line, '#' comments, blank lines skipped. Errors name PATH:LINE.
std::vector<TriangleSides> read_triangle_table(const std::string& path);

// The rows of a `bispec measure` or `bispec combine` HDF5 file, read with the raw HDF5 helpers. The
// kind is "combined" if the root has the attribute `n_realizations` (docs/conventions.md: Realization suites), else "measurement".
struct EffectiveTriangles {
  std::string kind;
  std::vector<long long> i1, i2, i3;           // bin indices
  std::vector<double> k1_eff, k2_eff, k3_eff;  // effective sides, h/Mpc (0 or NaN: no triangle)
  double redshift = 0;                         // root attribute `redshift`
  std::optional<double> fnl;                   // root attribute `fnl`, when present
  PrimordialTemplate fnl_template =
      PrimordialTemplate::local;               // root attribute `fnl_template`; absent: local
  std::optional<long long> n_realizations;     // combined files only
  std::optional<double> box_size;              // root attribute `box_size` (Mpc/h), when present
  std::size_t size() const { return i1.size(); }
};
// Throws bispec::Error naming the file for anything missing or inconsistent.
EffectiveTriangles read_effective_triangles(const std::string& path);

// The shells and triangle bins the rows of `file` (read from `path`) were measured in: the binning of
// its root attributes box_size, ngrid, dk, kmin and kmax (docs/conventions.md: Output file), and one
// bin triple per row. Throws bispec::Error naming the file for a missing attribute or a row outside
// the bins.
struct MeasuredBins {
  Binning binning;
  std::vector<Triangle> triangles;
};
MeasuredBins read_measured_bins(const std::string& path, const EffectiveTriangles& file);

}  // namespace bispec
