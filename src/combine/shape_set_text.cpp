// Text tables of the shape sets (docs/conventions.md: Realization suites), in the manner of the
// measurement's --text (docs/conventions.md: Output file): `# name = value` lines, then `# columns: ...`,
// then one whitespace-separated row per triangle, so that np.loadtxt reads the numbers and the last
// comment line names them.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/error.hpp"
#include "bispec/estimate/columns.hpp"
#include "bispec/output/grid_binning.hpp"

namespace bispec {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// The set's own lines, shared by both kinds of file.
void write_set_header(std::FILE* out, const ShapeSet& set) {
  std::fprintf(out, "# set = %s\n# x_column = %s\n", set.name.c_str(), set.x_column.c_str());
  if (set.generic) {
    std::fprintf(out, "# generic_k1 = %.17g\n# generic_k2 = %.17g\n", set.k1, set.k2);
    if (!set.theta_range.empty()) std::fprintf(out, "# theta_range = %s\n", set.theta_range.c_str());
  }
}

// The row columns every file has (docs/conventions.md: Output file), after θ for a generic set.
void write_row_start(std::FILE* out, const TriangleRows& b, const ShapeSet& set, std::size_t n) {
  const std::size_t r = set.rows[n];
  if (set.generic) std::fprintf(out, "%.10e %.10e ", set.theta[n], set.theta[n] / kPi);
  std::fprintf(out, "%d %d %d", b.i1[r], b.i2[r], b.i3[r]);
  for (const double v : {b.k1[r], b.k2[r], b.k3[r], b.k1_eff[r], b.k2_eff[r], b.k3_eff[r], b.cos12_eff[r]})
    std::fprintf(out, " %.10e", v);
  std::fprintf(out, " %lld", static_cast<long long>(b.ntri[r]));
}

void write_columns_line(std::FILE* out, const ShapeSet& set, const std::string& values) {
  std::fprintf(out, "# columns:%s i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri %s\n",
               set.generic ? " theta_eff theta_eff_over_pi" : "", values.c_str());
  if (set.rows.empty()) std::fprintf(out, "# no rows: %s\n", set.why_empty.c_str());
}

void write_combined(std::FILE* out, const CombinedMeasurement& c, const ShapeSet& set) {
  std::fprintf(out, "# bispec %s combine: %s\n", c.version.c_str(), set.description.c_str());
  write_set_header(out, set);
  std::fprintf(out,
               "# n_realizations = %d\n# fnl = %.17g\n# fnl_template = %s\n# redshift = %.17g\n# seeds =",
               c.n_realizations, c.fnl, to_string(c.fnl_template), c.redshift);
  for (const long long seed : c.seeds) std::fprintf(out, " %lld", seed);
  std::fprintf(out, "\n");
  write_grid_lines(out, c.box_size, c.ngrid, static_cast<std::uint64_t>(c.n_particles));
  if (!c.provenance.made_by.empty()) std::fprintf(out, "# fields_made_by = %s\n", c.provenance.made_by.c_str());
  write_binning_lines(out, grid_binning_of(c));
  write_assignment_lines(out, grid_binning_of(c));
  if (c.has_ng)
    std::fprintf(out,
                 "# per realization: ratio = B(+fnl)/B(0), diff = B(+fnl) - B(0)%s; *_err = sample std / "
                 "sqrt(n_realizations)\n",
                 c.has_minus ? ", even = [B(+fnl) + B(-fnl) - 2 B(0)]/2" : "");
  else
    std::fprintf(out,
                 "# Gaussian only (fnl = 0): *_mean over the realizations, *_err = sample std / "
                 "sqrt(n_realizations)\n");
  if (!c.los.empty()) std::fprintf(out, "# los = %s\n", c.los.c_str());
  // The columns, each a mean and its error: B's and Q's, then the multipoles' (docs/conventions.md:
  // Redshift space) in the same manner without a ratio.
  const CombinedBispectrum& b = c.bispectrum;
  std::vector<std::pair<std::string, const MeanAndError*>> stats = {{"B_G", &b.B_G}};
  if (c.has_ng) stats.push_back({"B_NG", &b.B_NG});
  stats.push_back({"Q_G", &b.Q_G});
  if (c.has_ng) stats.insert(stats.end(), {{"ratio", &b.ratio}, {"diff", &b.diff}});
  if (c.has_minus) stats.push_back({"even", &b.even});
  for (const CombinedColumn& column : b.multipoles) {
    stats.push_back({column.name + "_G", &column.G});
    if (c.has_ng)
      stats.insert(stats.end(), {{column.name + "_NG", &column.NG}, {column.name + "_diff", &column.diff}});
    if (c.has_minus) stats.push_back({column.name + "_even", &column.even});
  }
  std::string values;
  for (const auto& [name, stat] : stats)
    values += (values.empty() ? "" : " ") + name + "_mean " + name + "_err";
  write_columns_line(out, set, values);

  for (std::size_t n = 0; n < set.rows.size(); ++n) {
    write_row_start(out, b, set, n);
    for (const auto& stat : stats)
      std::fprintf(out, " %.10e %.10e", stat.second->mean[set.rows[n]], stat.second->err[set.rows[n]]);
    std::fprintf(out, "\n");
  }
}

void write_single(std::FILE* out, const Measurement& m, const ShapeSet& set) {
  std::fprintf(out, "# bispec %s measurement of %s: %s\n", m.version.c_str(), m.input.c_str(),
               set.description.c_str());
  write_set_header(out, set);
  std::fprintf(out, "# redshift = %.17g\n", m.redshift);
  if (m.fnl) std::fprintf(out, "# fnl = %.17g\n# fnl_template = %s\n", *m.fnl, to_string(m.fnl_template));
  if (m.seed) std::fprintf(out, "# seed = %lld\n", *m.seed);
  write_grid_lines(out, m.box_size, m.ngrid, static_cast<std::uint64_t>(m.n_particles));
  if (!m.provenance.made_by.empty()) std::fprintf(out, "# fields_made_by = %s\n", m.provenance.made_by.c_str());
  write_binning_lines(out, grid_binning_of(m));
  write_assignment_lines(out, grid_binning_of(m));
  std::fprintf(out, "# shot_noise = %.17g\n# shot_noise_mode = %s\n", m.shot_noise,
               m.shot_noise_mode.c_str());
  std::fprintf(
      out, "# B_err_gauss = sqrt(var_gauss), the Gaussian error of B (docs/conventions.md: Estimators)\n");
  if (!m.los.empty()) std::fprintf(out, "# los = %s\n", m.los.c_str());
  const BispectrumTable& b = m.bispectrum();
  // The measured multipoles after B's columns (docs/conventions.md: Redshift space).
  std::vector<const std::vector<double>*> multipoles;
  std::string values = "B B_shot Q P_k1 P_k2 P_k3 var_gauss B_err_gauss";
  for (const Column<BispectrumTable>& c : present_columns(b, bispectrum_columns()))
    if (c.optional) {
      multipoles.push_back(&double_column(b, c));
      values += " " + c.name;
    }
  write_columns_line(out, set, values);
  for (std::size_t n = 0; n < set.rows.size(); ++n) {
    const std::size_t r = set.rows[n];
    write_row_start(out, b, set, n);
    for (const double v :
         {b.B[r], b.B_shot[r], b.Q[r], b.P_k1[r], b.P_k2[r], b.P_k3[r], b.var_gauss[r], std::sqrt(b.var_gauss[r])})
      std::fprintf(out, " %.10e", v);
    for (const std::vector<double>* column : multipoles) std::fprintf(out, " %.10e", (*column)[r]);
    std::fprintf(out, "\n");
  }
}

void write_file(const std::string& file_path, const std::string& report_path,
                const std::function<void(std::FILE*)>& contents) {
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(file_path.c_str(), "w"));
  if (!out) throw Error(report_path, "cannot create file");
  contents(out.get());
  const bool failed = std::ferror(out.get()) != 0;
  if (std::fclose(out.release()) != 0 || failed) throw Error(report_path, "cannot write file (disk full?)");
}

}  // namespace

void write_shape_set_text(const CombinedMeasurement& c, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path) {
  write_file(file_path, report_path, [&](std::FILE* out) { write_combined(out, c, set); });
}

void write_shape_set_text(const Measurement& m, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path) {
  write_file(file_path, report_path, [&](std::FILE* out) { write_single(out, m, set); });
}

}  // namespace bispec
