#include "bispec/theory/run_theory.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/io/atomic_output.hpp"
#include "bispec/io/measurement_writer.hpp"
#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/transfer.hpp"
#include "bispec/theory/tree_level.hpp"
#include "bispec/version.hpp"

namespace bispec {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9e", value);
  return text;
}

std::string short_number(double value) {
  std::ostringstream out;
  out.precision(8);
  out << value;
  return out.str();
}

// The spectrum with wiggles from --transfer; the no-wiggle one is always EH98's (SPEC §11 uses it for
// SC01's slope and for k_nl), and equals the first with --transfer eh98-nowiggle.
LinearPower make_power(const TheoryParams& params) {
  std::shared_ptr<const TransferFunction> transfer = make_transfer(params.transfer, params.cosmology);
  return LinearPower(params.cosmology, std::move(transfer),
                     std::make_shared<EisensteinHuNoWiggleTransfer>(params.cosmology));
}

// `name: value` lines describing the model at z, shared by the summary and the table headers.
std::vector<std::pair<std::string, std::string>> describe_model(const LinearPower& power, double z) {
  std::vector<std::pair<std::string, std::string>> items = {{"z", short_number(z)},
                                                            {"transfer", power.transfer().name()}};
  for (auto& item : power.params().describe()) items.push_back(std::move(item));
  const Background& bg = power.background();
  items.emplace_back("D", short_number(bg.growth_factor(z)));
  items.emplace_back("f", short_number(bg.growth_rate(z)));
  items.emplace_back("sigma8", short_number(power.sigma8(z)));
  items.emplace_back("sigma8_z0", short_number(power.sigma8(0.0)));
  items.emplace_back("k_nl", short_number(power.nonlinear_scale(z)));
  return items;
}

// Writes a '#'-headed table through a temporary file that is renamed into place when complete.
void write_table(const TheoryParams& params, const std::vector<std::pair<std::string, std::string>>& header,
                 const std::string& columns, const std::vector<std::string>& rows) {
  ensure_can_write(params.output, params.overwrite);
  TemporaryOutput temporary(params.output);
  {
    std::ofstream out(temporary.path());
    if (!out) throw Error(params.output, std::string("cannot write: ") + std::strerror(errno));
    out << "# bispec " << version_string << " theory " << to_string(params.action) << " (tree level)\n";
    for (const auto& [name, value] : header) out << "# " << name << ": " << value << "\n";
    out << "# columns: " << columns << "\n";
    for (const std::string& row : rows) out << row << "\n";
    out.flush();
    if (!out) throw Error(params.output, std::string("cannot write: ") + std::strerror(errno));
  }
  temporary.commit();
}

void run_summary(const TheoryParams& params) {
  const LinearPower power = make_power(params);
  std::string text;
  for (const auto& [name, value] : describe_model(power, *params.z)) text += name + ": " + value + "\n";
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

void run_power(const TheoryParams& params) {
  const LinearPower power = make_power(params);
  const double z = *params.z;
  std::vector<std::string> rows;
  const int nk = *params.nk;
  const double ln_min = std::log(*params.kmin), ln_max = std::log(*params.kmax);
  for (int i = 0; i < nk; ++i) {
    // Both ends exactly as given: the last point is kmax itself, not exp(log(kmax)).
    const double k = i == 0        ? *params.kmin
                     : i == nk - 1 ? *params.kmax
                                   : std::exp(ln_min + (ln_max - ln_min) * i / (nk - 1));
    rows.push_back(number(k) + " " + number(power.linear(k, z)) + " " + number(power.no_wiggle(k, z)));
  }
  auto header = describe_model(power, z);
  header.emplace_back("units", "k in h/Mpc, P in (Mpc/h)^3");
  write_table(params, header, "k P_lin P_nowiggle", rows);
}

// The k1 k2 k3 rows of a --triangles file: three numbers per line, '#' comments.
std::vector<TriangleSides> read_triangles(const std::string& path) {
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

std::string theory_columns(const TreeLevelBispectrum& b) {
  return number(b.B0) + " " + number(b.B112) + " " + number(b.B_tree) + " " + number(b.B_sc01);
}

void run_bispectrum(const TheoryParams& params) {
  std::vector<std::string> rows;
  std::vector<std::pair<std::string, std::string>> header;
  std::string columns;
  if (!params.from.empty()) {
    const Measurement m = read_measurement_hdf5(params.from);
    const double z = params.z ? *params.z : m.redshift;
    const LinearPower power = make_power(params);
    const TreeLevelModel model(power, z, params.fnl);
    const BispectrumTable& b = m.bispectrum;
    const std::string nan_columns = number(std::nan("")) + " " + number(std::nan("")) + " " +
                                    number(std::nan("")) + " " + number(std::nan(""));
    for (std::size_t r = 0; r < b.size(); ++r) {
      const TriangleSides t = {b.k1_eff[r], b.k2_eff[r], b.k3_eff[r]};
      std::string row = std::to_string(b.i1[r]) + " " + std::to_string(b.i2[r]) + " " +
                        std::to_string(b.i3[r]) + " " + number(t.k1) + " " + number(t.k2) + " " +
                        number(t.k3) + " ";
      // A shell triple without fundamental triangles has no effective triangle: no prediction.
      const bool has_triangle = t.k1 > 0 && t.k2 > 0 && t.k3 > 0 && std::isfinite(t.k1 + t.k2 + t.k3);
      if (has_triangle) {
        try {
          row += theory_columns(model.evaluate(t));
        } catch (const Error& e) {
          throw Error(params.from, "bispectrum row " + std::to_string(r) + ": " + e.what());
        }
      } else {
        row += nan_columns;
      }
      rows.push_back(std::move(row));
    }
    header = describe_model(power, z);
    header.emplace_back("fnl", short_number(params.fnl));
    header.emplace_back("from", params.from);
    if (m.fnl) header.emplace_back("measurement_fnl", short_number(*m.fnl));
    header.emplace_back("measurement_redshift", short_number(m.redshift));
    header.emplace_back("note", "k1 k2 k3 are the effective sides k1_eff k2_eff k3_eff of each row");
    columns = "i1 i2 i3 k1 k2 k3 B0 B112 B_tree B_sc01";
  } else {
    const std::vector<TriangleSides> triangles = read_triangles(params.triangles);
    const double z = *params.z;
    const LinearPower power = make_power(params);
    const TreeLevelModel model(power, z, params.fnl);
    for (const TriangleSides& t : triangles)
      rows.push_back(number(t.k1) + " " + number(t.k2) + " " + number(t.k3) + " " +
                     theory_columns(model.evaluate(t)));
    header = describe_model(power, z);
    header.emplace_back("fnl", short_number(params.fnl));
    header.emplace_back("triangles", params.triangles);
    columns = "k1 k2 k3 B0 B112 B_tree B_sc01";
  }
  header.emplace_back("units", "k in h/Mpc, B in (Mpc/h)^6; B_sc01 is for Gaussian initial conditions");
  write_table(params, header, columns, rows);
}

}  // namespace

void run_theory(const TheoryParams& params, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // Rank 0 does the (sub-second) work; collective_try turns its failure into everyone's.
  collective_try(comm, [&] {
    if (rank != 0) return;
    switch (params.action) {
      case TheoryAction::summary:
        run_summary(params);
        break;
      case TheoryAction::power:
        run_power(params);
        break;
      case TheoryAction::bispectrum:
        run_bispectrum(params);
        break;
    }
  });
}

}  // namespace bispec
