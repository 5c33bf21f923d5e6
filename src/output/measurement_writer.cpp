#include "bispec/output/measurement_writer.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <memory>
#include <set>

#include "bispec/core/error.hpp"
#include "bispec/estimate/columns.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/output/grid_binning.hpp"
#include "bispec/output/table_text.hpp"
#include "bispec/output/triangle_rows_hdf5.hpp"

namespace bispec {

namespace {

template <class Table>
void check_rows(const Table& table, const Columns<Table>& columns, const std::string& group,
                const std::string& path) {
  const std::size_t rows = table.size();
  for (const Column<Table>& c : columns)
    if (column_rows(table, c) != rows && !(c.optional && column_rows(table, c) == 0))
      throw Error(path, group + " column " + c.name + " has " + std::to_string(column_rows(table, c)) +
                            " rows, expected " + std::to_string(rows));
}

// Calls power(group name, table) and bispectrum(group name, table) for every spectrum, in the file's
// order (spectrum_group); the power groups alone when the bispectrum was not measured.
template <class PowerFn, class BispectrumFn>
void for_each_table(const Measurement& m, PowerFn power, BispectrumFn bispectrum) {
  for (const auto& p : m.power_spectra) power(spectrum_group(m, p.key, "power"), p.table);
  if (m.bispectrum_measured)
    for (const auto& b : m.bispectra) bispectrum(spectrum_group(m, b.key, "bispectrum"), b.table);
}

// A spectrum whose key does not fit the file's layout (docs/conventions.md: Output file), or two of one
// name, would be written under a group no reader looks for.
void check_keys(const Measurement& m, const std::string& path) {
  std::set<std::string> groups;
  const auto check = [&](const SpectrumKey& key, const std::string& kind, std::size_t legs) {
    const bool known_letters = std::all_of(key.letters.begin(), key.letters.end(), [&](char x) {
      return std::any_of(m.inputs.begin(), m.inputs.end(), [&](const InputSummary& in) { return in.letter[0] == x; });
    });
    const bool fits = m.several_inputs()
                          ? key.axis.empty() && key.letters.size() == legs && known_letters
                          : key.letters == "A" && (key.axis.empty() || m.los == "all");
    const std::string group = spectrum_group(m, key, kind);
    if (!fits) throw Error(path, "cannot write the spectrum " + group + ": it does not fit the file's layout");
    if (!groups.insert(group).second) throw Error(path, "cannot write two spectra named " + group);
  };
  for (const auto& p : m.power_spectra) check(p.key, "power", 2);
  for (const auto& b : m.bispectra) check(b.key, "bispectrum", 3);
  if (m.several_inputs() || m.los != "all") return;
  for (const char* axis : {"x", "y", "z"})
    for (const std::string kind : {"power", "bispectrum"}) {
      const std::string group = spectrum_group(m, SpectrumKey("A", axis), kind);
      if ((kind == "power" || m.bispectrum_measured) && !groups.count(group))
        throw Error(path, "cannot write a measurement along every axis (los = all) without " + group);
    }
}

void check_tables(const Measurement& m, const std::string& path) {
  check_keys(m, path);
  for_each_table(
      m, [&](const std::string& group, const PowerSpectrumTable& p) { check_rows(p, power_columns(), group, path); },
      [&](const std::string& group, const BispectrumTable& b) { check_rows(b, bispectrum_columns(), group, path); });
}

void write_hdf5_contents(hid_t file, const Measurement& m, const std::string& path) {
  write_grid_binning(file, grid_binning_of(m), path);
  h5::write_attribute(file, "bispectrum_measured", m.bispectrum_measured ? 1 : 0, path);
  if (m.bispectrum_measured) h5::write_attribute(file, "shell_grid", m.shell_grid, path);
  h5::write_attribute(file, "n_particles", static_cast<std::uint64_t>(m.n_particles), path);
  h5::write_attribute(file, "shot_noise", m.shot_noise, path);
  h5::write_attribute(file, "shot_noise_mode", m.shot_noise_mode, path);
  h5::write_attribute(file, "shot_noise_exceeds_power", m.shot_noise_exceeds_power, path);
  if (!m.los.empty()) h5::write_attribute(file, "los", m.los, path);
  if (!m.shot_noise_warning.empty()) h5::write_attribute(file, "shot_noise_warning", m.shot_noise_warning, path);
  h5::write_attribute(file, "redshift", m.redshift, path);
  h5::write_attribute(file, "input", m.input, path);
  h5::write_attribute(file, "n_ranks", m.n_ranks, path);
  h5::write_attribute(file, "version", m.version, path);
  if (m.fnl) h5::write_attribute(file, "fnl", *m.fnl, path);
  if (m.fnl) h5::write_attribute(file, "fnl_template", std::string(to_string(m.fnl_template)), path);
  if (m.seed) h5::write_attribute(file, "seed", *m.seed, path);
  write_provenance(file, m.provenance, path);
  for (const InputSummary& in : m.inputs) {
    const std::string x = "_" + in.letter;
    h5::write_attribute(file, "input" + x, in.input, path);
    h5::write_attribute(file, "n_particles" + x, in.n_particles, path);
    h5::write_attribute(file, "mas" + x, in.mas, path);
    h5::write_attribute(file, "interlacing" + x, in.interlacing ? 1 : 0, path);
    h5::write_attribute(file, "shot_noise" + x, in.shot_noise, path);
    h5::write_attribute(file, "shot_noise_mode" + x, in.shot_noise_mode, path);
  }
  if (m.several_inputs() && m.bispectrum_measured)
    h5::write_attribute(file, "combinations", combination_letters(m), path);

  const h5::Id options = h5::create_group(file, "options", path, /*track_attribute_order=*/true);
  for (const auto& [name, value] : m.options) h5::write_attribute(options.get(), name, value, path);

  for_each_table(
      m,
      [&](const std::string& name, const PowerSpectrumTable& p) {
        const h5::Id group = h5::create_group(file, name, path);
        write_columns(group.get(), p, present_columns(p, power_columns()), path);
      },
      [&](const std::string& name, const BispectrumTable& b) {
        const h5::Id group = h5::create_group(file, name, path);
        write_columns(group.get(), b, present_columns(b, bispectrum_columns()), path);
      });
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

template <class Table>
void print_table(std::FILE* out, const Table& table, const Columns<Table>& all_columns) {
  const Columns<Table> columns = present_columns(table, all_columns);
  std::fprintf(out, "# columns: %s\n", column_names(columns).c_str());
  for (std::size_t r = 0; r < table.size(); ++r) {
    print_row(out, table, columns, r);
    std::fprintf(out, "\n");
  }
}

// The '#' lines both tables start with: what was measured, and how.
void write_text_header(std::FILE* out, const Measurement& m, const char* table) {
  std::fprintf(out, "# bispec %s measurement of %s: %s\n", m.version.c_str(), m.input.c_str(), table);
  write_grid_lines(out, m.box_size, m.ngrid, static_cast<std::uint64_t>(m.n_particles));
  std::fprintf(out, "# bispectrum_measured = %d\n", m.bispectrum_measured ? 1 : 0);
  if (m.bispectrum_measured) std::fprintf(out, "# shell_grid = %d\n", m.shell_grid);
  write_assignment_lines(out, grid_binning_of(m));
  write_binning_lines(out, grid_binning_of(m));
  std::fprintf(out, "# shot_noise = %.17g\n# shot_noise_mode = %s\n", m.shot_noise,
               m.shot_noise_mode.c_str());
  std::fprintf(out, "# shot_noise_exceeds_power = %d\n", m.shot_noise_exceeds_power);
  if (!m.los.empty()) std::fprintf(out, "# los = %s\n", m.los.c_str());
  if (!m.shot_noise_warning.empty()) std::fprintf(out, "# shot_noise_warning = %s\n", m.shot_noise_warning.c_str());
  std::fprintf(out, "# redshift = %.17g\n# input = %s\n# n_ranks = %d\n# version = %s\n", m.redshift,
               m.input.c_str(), m.n_ranks, m.version.c_str());
  if (m.fnl) std::fprintf(out, "# fnl = %.17g\n# fnl_template = %s\n", *m.fnl, to_string(m.fnl_template));
  if (m.seed) std::fprintf(out, "# seed = %lld\n", *m.seed);
  if (!m.provenance.made_by.empty()) std::fprintf(out, "# fields_made_by = %s\n", m.provenance.made_by.c_str());
  for (const InputSummary& in : m.inputs)
    std::fprintf(out,
                 "# input_%s = %s\n# n_particles_%s = %" PRIu64
                 "\n# mas_%s = %s\n# interlacing_%s = %d\n# shot_noise_%s = %.17g\n# shot_noise_mode_%s = %s\n",
                 in.letter.c_str(), in.input.c_str(), in.letter.c_str(), in.n_particles, in.letter.c_str(),
                 in.mas.c_str(), in.letter.c_str(), in.interlacing ? 1 : 0, in.letter.c_str(), in.shot_noise,
                 in.letter.c_str(), in.shot_noise_mode.c_str());
  if (m.several_inputs() && m.bispectrum_measured)
    std::fprintf(out, "# combinations = %s\n", combination_letters(m).c_str());
  for (const auto& [name, value] : m.options)
    std::fprintf(out, "# option %s = %s\n", name.c_str(), value.c_str());
}

// With several inputs each table follows a blank line and its group's name.
void write_bispectrum_text(std::FILE* out, const Measurement& m) {
  write_text_header(out, m, "bispectrum, one row per triangle bin");
  for_each_table(
      m, [](const std::string&, const PowerSpectrumTable&) {},
      [&](const std::string& name, const BispectrumTable& b) {
        if (name != "bispectrum") std::fprintf(out, "\n# %s\n", name.c_str());
        print_table(out, b, bispectrum_columns());
      });
}

void write_power_text(std::FILE* out, const Measurement& m) {
  write_text_header(out, m, "power spectrum, one row per shell");
  for_each_table(
      m,
      [&](const std::string& name, const PowerSpectrumTable& p) {
        if (name != "power") std::fprintf(out, "\n# %s\n", name.c_str());
        print_table(out, p, power_columns());
      },
      [](const std::string&, const BispectrumTable&) {});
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

std::vector<std::string> text_table_paths(const std::string& text_path, bool bispectrum_measured) {
  if (!bispectrum_measured) return {power_table_path(text_path)};
  return {text_path, power_table_path(text_path)};
}

void write_measurement_text(const Measurement& m, const std::string& path, bool overwrite) {
  check_tables(m, path);
  const std::string power_path = power_table_path(path);
  for (const std::string& table : text_table_paths(path, m.bispectrum_measured)) ensure_can_write(table, overwrite);
  TemporaryOutput power(power_path);
  write_text_table(power, m, write_power_text);
  if (!m.bispectrum_measured) {
    power.commit();
    return;
  }
  TemporaryOutput triangles(path);
  write_text_table(triangles, m, write_bispectrum_text);
  power.commit();
  triangles.commit();
}

namespace {
std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

template <class Table>
Table read_table(hid_t root, const std::string& name, const Columns<Table>& columns, const std::string& path) {
  const h5::Id group = h5::open_group(root, name, path);
  Table t;
  read_columns(group.get(), t, columns, path);
  return t;
}
}  // namespace

Measurement read_measurement_hdf5(const std::string& path) {
  const h5::Id file = h5::open_file(path);
  const hid_t root = file.get();
  Measurement m;
  set_grid_binning(m, read_grid_binning(root, path));
  // Files written before the shell grid existed ran every stage on the mesh.
  // Files written before power-only runs existed all hold the bispectrum.
  if (h5::has_attribute(root, "bispectrum_measured"))
    m.bispectrum_measured = h5::read_attribute_integer(root, "bispectrum_measured", "", path) != 0;
  m.shell_grid = h5::has_attribute(root, "shell_grid")
                     ? static_cast<int>(h5::read_attribute_integer(root, "shell_grid", "", path))
                     : m.ngrid;
  m.n_particles = static_cast<std::uint64_t>(h5::read_attribute_integer(root, "n_particles", "", path));
  m.shot_noise = h5::read_attribute_double(root, "shot_noise", "", path);
  if (h5::has_attribute(root, "shot_noise_mode"))
    m.shot_noise_mode = h5::read_attribute_string(root, "shot_noise_mode", "", path);
  if (h5::has_attribute(root, "shot_noise_exceeds_power"))
    m.shot_noise_exceeds_power = static_cast<int>(h5::read_attribute_integer(root, "shot_noise_exceeds_power", "", path));
  if (h5::has_attribute(root, "los")) m.los = h5::read_attribute_string(root, "los", "", path);
  if (h5::has_attribute(root, "shot_noise_warning"))
    m.shot_noise_warning = h5::read_attribute_string(root, "shot_noise_warning", "", path);
  m.redshift = h5::read_attribute_double(root, "redshift", "", path);
  m.input = h5::read_attribute_string(root, "input", "", path);
  m.n_ranks = static_cast<int>(h5::read_attribute_integer(root, "n_ranks", "", path));
  m.version = h5::read_attribute_string(root, "version", "", path);
  if (h5::has_attribute(root, "fnl")) m.fnl = h5::read_attribute_double(root, "fnl", "", path);
  if (h5::has_attribute(root, "fnl_template"))  // absent: local
    m.fnl_template =
        primordial_template_attribute(h5::read_attribute_string(root, "fnl_template", "", path), path);
  if (h5::has_attribute(root, "seed")) m.seed = h5::read_attribute_integer(root, "seed", "", path);
  m.provenance = read_provenance(root, path);

  if (h5::is_group(root, "options")) {
    const h5::Id options = h5::open_group(root, "options", path);
    for (const auto& name : h5::attribute_names(options.get(), path))
      m.options.emplace_back(name, h5::read_attribute_string(options.get(), name, "options", path));
  }

  if (!h5::has_attribute(root, "input_A")) {
    std::vector<SpectrumKey> keys{SpectrumKey()};
    if (m.los == "all")
      for (const char* axis : {"x", "y", "z"}) keys.emplace_back("A", axis);
    for (const SpectrumKey& key : keys) {
      m.power_spectra.push_back({key, read_table(root, spectrum_group(m, key, "power"), power_columns(), path)});
      if (m.bispectrum_measured)
        m.bispectra.push_back(
            {key, read_table(root, spectrum_group(m, key, "bispectrum"), bispectrum_columns(), path)});
    }
  } else {
    for (const char* letter : {"A", "B", "C"}) {
      const std::string x = std::string("_") + letter;
      if (!h5::has_attribute(root, "input" + x)) break;
      InputSummary in;
      in.letter = letter;
      in.input = h5::read_attribute_string(root, "input" + x, "", path);
      in.n_particles = static_cast<std::uint64_t>(h5::read_attribute_integer(root, "n_particles" + x, "", path));
      in.mas = h5::read_attribute_string(root, "mas" + x, "", path);
      in.interlacing = h5::read_attribute_integer(root, "interlacing" + x, "", path) != 0;
      in.shot_noise = h5::read_attribute_double(root, "shot_noise" + x, "", path);
      in.shot_noise_mode = h5::read_attribute_string(root, "shot_noise_mode" + x, "", path);
      m.inputs.push_back(in);
    }
    for (std::size_t a = 0; a < m.inputs.size(); ++a)
      for (std::size_t b = a; b < m.inputs.size(); ++b) {
        const SpectrumKey key(m.inputs[a].letter + m.inputs[b].letter);
        m.power_spectra.push_back({key, read_table(root, spectrum_group(m, key, "power"), power_columns(), path)});
      }
    const std::string combinations =
        m.bispectrum_measured ? h5::read_attribute_string(root, "combinations", "", path) : std::string();
    for (const std::string& letters : combinations.empty() ? std::vector<std::string>() : split_commas(combinations))
      m.bispectra.push_back(
          {letters, read_table(root, spectrum_group(m, letters, "bispectrum"), bispectrum_columns(), path)});
  }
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
