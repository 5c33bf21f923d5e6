#include "bispec/theory/triangle_sources.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bispec/core/error.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/grid_binning.hpp"

namespace bispec {

std::vector<TriangleSides> read_triangle_table(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path, "is a directory, not a triangle table");
  std::ifstream in(path);
  if (!in) throw Error(path, std::string("cannot read triangle table: ") + std::strerror(errno));
  std::vector<TriangleSides> triangles;
  std::string line;
  for (int number_of_line = 1; std::getline(in, line); ++number_of_line) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::vector<double> values;
    std::string field;
    const std::string where = path + ":" + std::to_string(number_of_line);
    while (fields >> field) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0' || !std::isfinite(value))
        throw Error(where, "'" + field + "' is not a number");
      values.push_back(value);
    }
    if (values.empty()) continue;
    if (values.size() != 3)
      throw Error(where, "expected 3 columns (k1 k2 k3), got " + std::to_string(values.size()));
    const TriangleSides t = {values[0], values[1], values[2]};
    try {
      cos_theta12(t);
    } catch (const Error& e) {
      throw Error(where, e.what());
    }
    triangles.push_back(t);
  }
  if (triangles.empty()) throw Error(path, "holds no triangles");
  return triangles;
}

EffectiveTriangles read_effective_triangles(const std::string& path) {
  const h5::QuietErrors quiet_hdf5;
  if (std::filesystem::is_directory(path)) throw Error(path, "is a directory, not an HDF5 file");
  const h5::Id file = h5::open_file(path);
  const hid_t root = file.get();
  EffectiveTriangles t;
  // docs/conventions.md: Realization suites: a combined file is the one with `n_realizations` at the root.
  t.kind = h5::has_attribute(root, "n_realizations") ? "combined" : "measurement";
  if (t.kind == "combined") t.n_realizations = h5::read_attribute_integer(root, "n_realizations", "", path);
  t.redshift = h5::read_attribute_double(root, "redshift", "", path);
  if (h5::has_attribute(root, "box_size")) t.box_size = h5::read_attribute_double(root, "box_size", "", path);
  if (h5::has_attribute(root, "fnl")) t.fnl = h5::read_attribute_double(root, "fnl", "", path);
  if (h5::has_attribute(root, "fnl_template"))
    t.fnl_template =
        primordial_template_attribute(h5::read_attribute_string(root, "fnl_template", "", path), path);
  if (h5::has_attribute(root, "bispectrum_measured") &&
      h5::read_attribute_integer(root, "bispectrum_measured", "", path) == 0)
    throw Error(path, "holds power spectra only (measured with --no-bispectrum): it has no triangles");
  if (!h5::is_group(root, "bispectrum"))
    throw Error(path, "no group bispectrum: not a `bispec measure` or `bispec combine` file");
  const h5::Id group = h5::open_group(root, "bispectrum", path);
  const hid_t b = group.get();
  t.i1 = h5::read_dataset_1d<long long>(b, "i1", path);
  t.i2 = h5::read_dataset_1d<long long>(b, "i2", path);
  t.i3 = h5::read_dataset_1d<long long>(b, "i3", path);
  t.k1_eff = h5::read_dataset_1d<double>(b, "k1_eff", path);
  t.k2_eff = h5::read_dataset_1d<double>(b, "k2_eff", path);
  t.k3_eff = h5::read_dataset_1d<double>(b, "k3_eff", path);
  const std::size_t n = t.i1.size();
  if (t.i2.size() != n || t.i3.size() != n || t.k1_eff.size() != n || t.k2_eff.size() != n ||
      t.k3_eff.size() != n)
    throw Error(path, "the columns of group bispectrum have different lengths");
  if (n == 0) throw Error(path, "group bispectrum has no rows");
  if (!std::isfinite(t.redshift) || t.redshift <= -1)
    throw Error(path, "attribute redshift must be a number > -1");
  return t;
}

MeasuredBins read_measured_bins(const std::string& path, const EffectiveTriangles& file) {
  const h5::QuietErrors quiet_hdf5;
  const h5::Id handle = h5::open_file(path);
  const GridBinning g = read_grid_binning(handle.get(), path);
  MeasuredBins bins;
  try {
    bins.binning = make_binning(g.ngrid, g.box_size, g.dk, g.kmin, g.kmax, true);
  } catch (const Error& e) {
    throw Error(path, std::string("its binning attributes: ") + e.what());
  }
  const Binning& b = bins.binning;
  for (std::size_t r = 0; r < file.size(); ++r) {
    const long long i = file.i1[r], j = file.i2[r], l = file.i3[r];
    if (!(0 <= i && i <= j && j <= l && l < b.n_bispec))
      throw Error(path, "bispectrum row " + std::to_string(r) + ": bins (" + std::to_string(i) + ", " +
                            std::to_string(j) + ", " + std::to_string(l) + ") are not sorted bins below " +
                            std::to_string(b.n_bispec) + " (its kmax)");
    const Triangle t{static_cast<int>(i), static_cast<int>(j), static_cast<int>(l),
                     b.center(static_cast<int>(l)) <=
                         b.center(static_cast<int>(i)) + b.center(static_cast<int>(j)) + 1e-12};
    bins.triangles.push_back(t);
  }
  return bins;
}

}  // namespace bispec
