// Text tables of the shape sets (docs/conventions.md: Realization suites), in the manner of the measurement's --text (docs/conventions.md: Output file):
// '#' lines, then `# columns: ...`, then one whitespace-separated row per triangle.
#include <cmath>
#include <cstdio>
#include <memory>

#include "bispec/combine/shape_sets.hpp"
#include "bispec/core/error.hpp"

namespace bispec {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

void write_contents(std::FILE* out, const CombinedMeasurement& c, const ShapeSet& set) {
  std::fprintf(out, "# bispec %s combine: %s\n", c.version.c_str(), set.description.c_str());
  std::fprintf(out, "# n_realizations = %d\n# fnl = %.17g\n# redshift = %.17g\n# seeds =", c.n_realizations,
               c.fnl, c.redshift);
  for (const long long seed : c.seeds) std::fprintf(out, " %lld", seed);
  std::fprintf(out, "\n# box_size = %.17g\n# ngrid = %d\n# dk = %.17g\n# kmin = %.17g\n# kmax = %.17g\n",
               c.box_size, c.ngrid, c.dk, c.kmin, c.kmax);
  std::fprintf(out, "# mas = %s\n# interlacing = %d\n", c.mas.c_str(), c.interlacing ? 1 : 0);
  std::fprintf(out,
               "# per realization: ratio = B(+fnl)/B(0), diff = B(+fnl) - B(0)%s; *_err = sample std / "
               "sqrt(n_realizations)\n",
               c.has_minus ? ", even = [B(+fnl) + B(-fnl) - 2 B(0)]/2" : "");
  std::fprintf(out,
               "# columns:%s i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B_G_mean B_G_err "
               "B_NG_mean B_NG_err Q_G_mean Q_G_err ratio_mean ratio_err diff_mean diff_err%s\n",
               set.generic ? " theta_eff theta_eff_over_pi" : "", c.has_minus ? " even_mean even_err" : "");
  if (set.rows.empty()) std::fprintf(out, "# no rows: %s\n", set.why_empty.c_str());

  const CombinedBispectrum& b = c.bispectrum;
  for (std::size_t n = 0; n < set.rows.size(); ++n) {
    const std::size_t r = set.rows[n];
    if (set.generic) std::fprintf(out, "%.10e %.10e ", set.theta[n], set.theta[n] / kPi);
    std::fprintf(out, "%d %d %d", b.i1[r], b.i2[r], b.i3[r]);
    for (const double v : {b.k1[r], b.k2[r], b.k3[r], b.k1_eff[r], b.k2_eff[r], b.k3_eff[r], b.cos12_eff[r]})
      std::fprintf(out, " %.10e", v);
    std::fprintf(out, " %lld", static_cast<long long>(b.ntri[r]));
    for (const MeanAndError* stat : {&b.B_G, &b.B_NG, &b.Q_G, &b.ratio, &b.diff})
      std::fprintf(out, " %.10e %.10e", stat->mean[r], stat->err[r]);
    if (c.has_minus) std::fprintf(out, " %.10e %.10e", b.even.mean[r], b.even.err[r]);
    std::fprintf(out, "\n");
  }
}

}  // namespace

void write_shape_set_text(const CombinedMeasurement& c, const ShapeSet& set, const std::string& file_path,
                          const std::string& report_path) {
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(file_path.c_str(), "w"));
  if (!out) throw Error(report_path, "cannot create file");
  write_contents(out.get(), c, set);
  const bool failed = std::ferror(out.get()) != 0;
  if (std::fclose(out.release()) != 0 || failed) throw Error(report_path, "cannot write file (disk full?)");
}

}  // namespace bispec
