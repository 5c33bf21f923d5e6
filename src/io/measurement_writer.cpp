#include "bispec/io/measurement_writer.hpp"

#include <cinttypes>
#include <cstdio>
#include <memory>

#include "bispec/core/error.hpp"
#include "bispec/io/atomic_output.hpp"
#include "bispec/io/hdf5_handle.hpp"
#include "bispec/io/triangle_rows_hdf5.hpp"

namespace bispec {

namespace {

template <class T>
void check_rows(const std::vector<T>& column, const char* name, std::size_t rows, const std::string& path) {
  if (column.size() != rows)
    throw Error(path, std::string("column ") + name + " has " + std::to_string(column.size()) +
                          " rows, expected " + std::to_string(rows));
}

void check_tables(const Measurement& m, const std::string& path) {
  const PowerSpectrumTable& p = m.power;
  const std::size_t np = p.size();
  check_rows(p.k_lo, "k_lo", np, path);
  check_rows(p.k_hi, "k_hi", np, path);
  check_rows(p.k_center, "k_center", np, path);
  check_rows(p.k_eff, "k_eff", np, path);
  check_rows(p.n_modes, "n_modes", np, path);
  const BispectrumTable& b = m.bispectrum;
  const std::size_t nb = b.size();
  check_rows(b.i1, "i1", nb, path);
  check_rows(b.i2, "i2", nb, path);
  check_rows(b.i3, "i3", nb, path);
  check_rows(b.k1, "k1", nb, path);
  check_rows(b.k2, "k2", nb, path);
  check_rows(b.k3, "k3", nb, path);
  check_rows(b.k1_eff, "k1_eff", nb, path);
  check_rows(b.k2_eff, "k2_eff", nb, path);
  check_rows(b.k3_eff, "k3_eff", nb, path);
  check_rows(b.cos12_eff, "cos12_eff", nb, path);
  check_rows(b.ntri, "ntri", nb, path);
  check_rows(b.B_shot, "B_shot", nb, path);
  check_rows(b.Q, "Q", nb, path);
  check_rows(b.P1, "P1", nb, path);
  check_rows(b.P2, "P2", nb, path);
  check_rows(b.P3, "P3", nb, path);
  check_rows(b.var_gauss, "var_gauss", nb, path);
}

void write_hdf5_contents(hid_t file, const Measurement& m, const std::string& path) {
  h5::write_attribute(file, "box_size", m.box_size, path);
  h5::write_attribute(file, "ngrid", m.ngrid, path);
  h5::write_attribute(file, "n_particles", static_cast<std::uint64_t>(m.n_particles), path);
  h5::write_attribute(file, "mas", m.mas, path);
  h5::write_attribute(file, "interlacing", m.interlacing ? 1 : 0, path);
  h5::write_attribute(file, "dk", m.dk, path);
  h5::write_attribute(file, "kmin", m.kmin, path);
  h5::write_attribute(file, "kmax", m.kmax, path);
  h5::write_attribute(file, "shot_noise", m.shot_noise, path);
  h5::write_attribute(file, "shot_noise_mode", m.shot_noise_mode, path);
  h5::write_attribute(file, "shot_noise_exceeds_power", m.shot_noise_exceeds_power, path);
  if (!m.shot_noise_warning.empty()) h5::write_attribute(file, "shot_noise_warning", m.shot_noise_warning, path);
  h5::write_attribute(file, "redshift", m.redshift, path);
  h5::write_attribute(file, "input", m.input, path);
  h5::write_attribute(file, "n_ranks", m.n_ranks, path);
  h5::write_attribute(file, "version", m.version, path);
  if (m.fnl) h5::write_attribute(file, "fnl", *m.fnl, path);
  if (m.seed) h5::write_attribute(file, "seed", *m.seed, path);
  write_provenance(file, m.provenance, path);

  const h5::Id options = h5::create_group(file, "options", path, /*track_attribute_order=*/true);
  for (const auto& [name, value] : m.options) h5::write_attribute(options.get(), name, value, path);

  const h5::Id power = h5::create_group(file, "power", path);
  const hid_t p = power.get();
  write_column(p, "k_lo", m.power.k_lo, H5T_IEEE_F64LE, path);
  write_column(p, "k_hi", m.power.k_hi, H5T_IEEE_F64LE, path);
  write_column(p, "k_center", m.power.k_center, H5T_IEEE_F64LE, path);
  write_column(p, "k_eff", m.power.k_eff, H5T_IEEE_F64LE, path);
  write_column(p, "P", m.power.P, H5T_IEEE_F64LE, path);
  write_column(p, "n_modes", m.power.n_modes, H5T_STD_I64LE, path);

  const BispectrumTable& t = m.bispectrum;
  const h5::Id bispectrum = h5::create_group(file, "bispectrum", path);
  const hid_t b = bispectrum.get();
  write_triangle_rows(b, t, path);
  write_column(b, "B", t.B, H5T_IEEE_F64LE, path);
  write_column(b, "B_shot", t.B_shot, H5T_IEEE_F64LE, path);
  write_column(b, "Q", t.Q, H5T_IEEE_F64LE, path);
  write_column(b, "P1", t.P1, H5T_IEEE_F64LE, path);
  write_column(b, "P2", t.P2, H5T_IEEE_F64LE, path);
  write_column(b, "P3", t.P3, H5T_IEEE_F64LE, path);
  write_column(b, "var_gauss", t.var_gauss, H5T_IEEE_F64LE, path);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// The '#' lines both tables start with: what was measured, and how.
void write_text_header(std::FILE* out, const Measurement& m, const char* table) {
  std::fprintf(out, "# bispec %s measurement of %s: %s\n", m.version.c_str(), m.input.c_str(), table);
  std::fprintf(out, "# box_size = %.17g\n# ngrid = %d\n# n_particles = %" PRIu64 "\n", m.box_size, m.ngrid,
               static_cast<std::uint64_t>(m.n_particles));
  std::fprintf(out, "# mas = %s\n# interlacing = %d\n", m.mas.c_str(), m.interlacing ? 1 : 0);
  std::fprintf(out, "# dk = %.17g\n# kmin = %.17g\n# kmax = %.17g\n", m.dk, m.kmin, m.kmax);
  std::fprintf(out, "# shot_noise = %.17g\n# shot_noise_mode = %s\n", m.shot_noise,
               m.shot_noise_mode.c_str());
  std::fprintf(out, "# shot_noise_exceeds_power = %d\n", m.shot_noise_exceeds_power);
  if (!m.shot_noise_warning.empty()) std::fprintf(out, "# shot_noise_warning = %s\n", m.shot_noise_warning.c_str());
  std::fprintf(out, "# redshift = %.17g\n# input = %s\n# n_ranks = %d\n# version = %s\n", m.redshift,
               m.input.c_str(), m.n_ranks, m.version.c_str());
  if (m.fnl) std::fprintf(out, "# fnl = %.17g\n", *m.fnl);
  if (m.seed) std::fprintf(out, "# seed = %lld\n", *m.seed);
  if (!m.provenance.made_by.empty()) std::fprintf(out, "# fields_made_by = %s\n", m.provenance.made_by.c_str());
  for (const auto& [name, value] : m.options)
    std::fprintf(out, "# option %s = %s\n", name.c_str(), value.c_str());
}

void write_bispectrum_text(std::FILE* out, const Measurement& m) {
  write_text_header(out, m, "bispectrum, one row per triangle bin");
  const BispectrumTable& b = m.bispectrum;
  std::fprintf(out,
               "# columns: i1 i2 i3 k1 k2 k3 k1_eff k2_eff k3_eff cos12_eff ntri B B_shot Q "
               "P1 P2 P3 var_gauss\n");
  for (std::size_t r = 0; r < b.size(); ++r) {
    std::fprintf(out, "%d %d %d", b.i1[r], b.i2[r], b.i3[r]);
    for (const double v : {b.k1[r], b.k2[r], b.k3[r], b.k1_eff[r], b.k2_eff[r], b.k3_eff[r], b.cos12_eff[r]})
      std::fprintf(out, " %.10e", v);
    std::fprintf(out, " %" PRId64, static_cast<std::int64_t>(b.ntri[r]));
    for (const double v : {b.B[r], b.B_shot[r], b.Q[r], b.P1[r], b.P2[r], b.P3[r], b.var_gauss[r]})
      std::fprintf(out, " %.10e", v);
    std::fprintf(out, "\n");
  }
}

void write_power_text(std::FILE* out, const Measurement& m) {
  write_text_header(out, m, "power spectrum, one row per shell");
  const PowerSpectrumTable& p = m.power;
  std::fprintf(out, "# columns: k_lo k_hi k_center k_eff P n_modes\n");
  for (std::size_t r = 0; r < p.size(); ++r)
    std::fprintf(out, "%.10e %.10e %.10e %.10e %.10e %" PRId64 "\n", p.k_lo[r], p.k_hi[r], p.k_center[r],
                 p.k_eff[r], p.P[r], static_cast<std::int64_t>(p.n_modes[r]));
}

// One text table under its temporary name; the caller commits.
void write_text_table(TemporaryOutput& output, const Measurement& m,
                      void (*contents)(std::FILE*, const Measurement&)) {
  const std::string& path = output.final_path();
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(output.path().c_str(), "w"));
  if (!out) throw Error(path, "cannot create file");
  contents(out.get(), m);
  const bool failed = std::ferror(out.get()) != 0;
  if (std::fclose(out.release()) != 0 || failed) throw Error(path, "cannot write file (disk full?)");
}

}  // namespace

void write_measurement_hdf5(const Measurement& m, const std::string& path, bool overwrite) {
  check_tables(m, path);
  ensure_can_write(path, overwrite);
  TemporaryOutput output(path);
  h5::Id file = h5::create_file(output.path());
  write_hdf5_contents(file.get(), m, path);
  h5::close_file(file, path);
  output.commit();
}

std::string power_table_path(const std::string& text_path) {
  const std::string txt = ".txt";
  const bool has_txt =
      text_path.size() > txt.size() && text_path.compare(text_path.size() - txt.size(), txt.size(), txt) == 0;
  return (has_txt ? text_path.substr(0, text_path.size() - txt.size()) : text_path) + ".power.txt";
}

void write_measurement_text(const Measurement& m, const std::string& path, bool overwrite) {
  check_tables(m, path);
  const std::string power_path = power_table_path(path);
  ensure_can_write(path, overwrite);
  ensure_can_write(power_path, overwrite);
  TemporaryOutput triangles(path), power(power_path);
  write_text_table(triangles, m, write_bispectrum_text);
  write_text_table(power, m, write_power_text);
  power.commit();
  triangles.commit();
}

Measurement read_measurement_hdf5(const std::string& path) {
  const h5::Id file = h5::open_file(path);
  const hid_t root = file.get();
  Measurement m;
  m.box_size = h5::read_attribute_double(root, "box_size", "", path);
  m.ngrid = static_cast<int>(h5::read_attribute_integer(root, "ngrid", "", path));
  m.n_particles = static_cast<std::uint64_t>(h5::read_attribute_integer(root, "n_particles", "", path));
  m.mas = h5::read_attribute_string(root, "mas", "", path);
  m.interlacing = h5::read_attribute_integer(root, "interlacing", "", path) != 0;
  m.dk = h5::read_attribute_double(root, "dk", "", path);
  m.kmin = h5::read_attribute_double(root, "kmin", "", path);
  m.kmax = h5::read_attribute_double(root, "kmax", "", path);
  m.shot_noise = h5::read_attribute_double(root, "shot_noise", "", path);
  if (h5::has_attribute(root, "shot_noise_mode"))
    m.shot_noise_mode = h5::read_attribute_string(root, "shot_noise_mode", "", path);
  if (h5::has_attribute(root, "shot_noise_exceeds_power"))
    m.shot_noise_exceeds_power = static_cast<int>(h5::read_attribute_integer(root, "shot_noise_exceeds_power", "", path));
  if (h5::has_attribute(root, "shot_noise_warning"))
    m.shot_noise_warning = h5::read_attribute_string(root, "shot_noise_warning", "", path);
  m.redshift = h5::read_attribute_double(root, "redshift", "", path);
  m.input = h5::read_attribute_string(root, "input", "", path);
  m.n_ranks = static_cast<int>(h5::read_attribute_integer(root, "n_ranks", "", path));
  m.version = h5::read_attribute_string(root, "version", "", path);
  if (h5::has_attribute(root, "fnl")) m.fnl = h5::read_attribute_double(root, "fnl", "", path);
  if (h5::has_attribute(root, "seed")) m.seed = h5::read_attribute_integer(root, "seed", "", path);
  m.provenance = read_provenance(root, path);

  if (h5::is_group(root, "options")) {
    const h5::Id options = h5::open_group(root, "options", path);
    for (const auto& name : h5::attribute_names(options.get(), path))
      m.options.emplace_back(name, h5::read_attribute_string(options.get(), name, "options", path));
  }

  const h5::Id power = h5::open_group(root, "power", path);
  const hid_t p = power.get();
  m.power.k_lo = h5::read_dataset_1d<double>(p, "k_lo", path);
  m.power.k_hi = h5::read_dataset_1d<double>(p, "k_hi", path);
  m.power.k_center = h5::read_dataset_1d<double>(p, "k_center", path);
  m.power.k_eff = h5::read_dataset_1d<double>(p, "k_eff", path);
  m.power.P = h5::read_dataset_1d<double>(p, "P", path);
  m.power.n_modes = h5::read_dataset_1d<std::int64_t>(p, "n_modes", path);

  BispectrumTable& t = m.bispectrum;
  const h5::Id bispectrum = h5::open_group(root, "bispectrum", path);
  const hid_t b = bispectrum.get();
  static_cast<TriangleRows&>(t) = read_triangle_rows(b, path);
  t.B = h5::read_dataset_1d<double>(b, "B", path);
  t.B_shot = h5::read_dataset_1d<double>(b, "B_shot", path);
  t.Q = h5::read_dataset_1d<double>(b, "Q", path);
  t.P1 = h5::read_dataset_1d<double>(b, "P1", path);
  t.P2 = h5::read_dataset_1d<double>(b, "P2", path);
  t.P3 = h5::read_dataset_1d<double>(b, "P3", path);
  t.var_gauss = h5::read_dataset_1d<double>(b, "var_gauss", path);
  check_tables(m, path);
  return m;
}

void write_provenance(hid_t object, const FieldProvenance& provenance, const std::string& path) {
  if (!provenance.made_by.empty()) h5::write_attribute(object, "fields_made_by", provenance.made_by, path);
  for (const auto& [name, value] : provenance.numbers) h5::write_attribute(object, "fields_" + name, value, path);
}

FieldProvenance read_provenance(hid_t object, const std::string& path) {
  FieldProvenance provenance;
  for (const std::string& name : h5::attribute_names(object, path)) {
    if (name == "fields_made_by")
      provenance.made_by = h5::read_attribute_string(object, name, "", path);
    else if (name.rfind("fields_", 0) == 0)
      provenance.numbers.emplace_back(name.substr(7), h5::read_attribute_double(object, name, "", path));
  }
  return provenance;
}

}  // namespace bispec
