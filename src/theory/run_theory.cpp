#include "bispec/theory/run_theory.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/atomic_output.hpp"
#include "bispec/core/hdf5_handle.hpp"
#include "bispec/estimate/multipole_orders.hpp"
#include "bispec/theory/binned_tree_level.hpp"
#include "bispec/theory/linear_power.hpp"
#include "bispec/theory/one_loop_bispectrum.hpp"
#include "bispec/theory/one_loop_power.hpp"
#include "bispec/theory/redshift_space.hpp"
#include "bispec/theory/transfer.hpp"
#include "bispec/theory/tree_level.hpp"
#include "bispec/theory/triangle_sources.hpp"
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

// The spectrum with wiggles from --transfer; the no-wiggle one is always EH98's (docs/conventions.md: Theory uses it for
// SC01's slope and for k_nl), and equals the first with --transfer eh98-nowiggle.
LinearPower make_power(const TheoryParams& params) {
  if (!params.power_table.empty()) {
    // The table fixes T and A_φ (docs/conventions.md: Initial conditions P = M² P_φ); the no-wiggle shape keeps the table's A_φ.
    PowerTableModel table = read_power_table(params.power_table, params.cosmology);
    CosmologyParams cosmology = params.cosmology;
    cosmology.A_phi = table.A_phi;
    return LinearPower(cosmology, std::move(table.transfer),
                       std::make_shared<EisensteinHuNoWiggleTransfer>(cosmology));
  }
  std::shared_ptr<const TransferFunction> transfer = make_transfer(params.transfer, params.cosmology);
  return LinearPower(params.cosmology, std::move(transfer),
                     std::make_shared<EisensteinHuNoWiggleTransfer>(params.cosmology));
}

using Header = std::vector<std::pair<std::string, std::string>>;

// `name: value` lines describing the model at z, shared by the summary and the table headers.
Header describe_model(const LinearPower& power, double z) {
  Header items = {{"z", short_number(z)}, {"transfer", power.transfer().name()}};
  for (auto& item : power.params().describe()) items.push_back(std::move(item));
  const Background& bg = power.background();
  items.emplace_back("D", short_number(bg.growth_factor(z)));
  items.emplace_back("f", short_number(bg.growth_rate(z)));
  items.emplace_back("sigma8", short_number(power.sigma8(z)));
  items.emplace_back("sigma8_z0", short_number(power.sigma8(0.0)));
  items.emplace_back("k_nl", short_number(power.nonlinear_scale(z)));
  return items;
}

// One output table: the header items, and the columns in order (bin indices are integers).
struct Column {
  std::string name;
  std::vector<double> values;
  bool integer = false;
};
struct Table {
  std::string group;  // "power" or "bispectrum": the HDF5 group, and the text banner
  std::string level;  // "tree level" or "one loop"
  Header header;
  std::vector<Column> columns;
};

// Header items that stay strings in HDF5 even if they happen to look like numbers.
bool is_text_item(const std::string& name) {
  static const std::set<std::string> text = {"transfer",  "template", "from", "from_kind",
                                             "triangles", "units",    "note", "level"};
  return text.count(name) != 0;
}

void write_text_table(const TheoryParams& params, const Table& table, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error(params.output, std::string("cannot write: ") + std::strerror(errno));
  out << "# bispec " << version_string << " theory " << to_string(params.action) << " (" << table.level
      << ")\n";
  for (const auto& [name, value] : table.header) out << "# " << name << ": " << value << "\n";
  out << "# columns:";
  for (const Column& c : table.columns) out << " " << c.name;
  out << "\n";
  const std::size_t rows = table.columns.front().values.size();
  std::string line;
  for (std::size_t r = 0; r < rows; ++r) {
    line.clear();
    for (const Column& c : table.columns) {
      if (!line.empty()) line += ' ';
      line += c.integer ? std::to_string(static_cast<long long>(c.values[r])) : number(c.values[r]);
    }
    out << line << "\n";
  }
  out.flush();
  if (!out) throw Error(params.output, std::string("cannot write: ") + std::strerror(errno));
}

// docs/conventions.md: Theory `T.h5`: root attributes (z, fnl, transfer, the cosmology and the derived D, f, σ8, k_nl,
// '-' in names spelled '_'), and a group with one 1-D dataset per column.
void write_hdf5_table(const TheoryParams& params, const Table& table, const std::string& path) {
  const h5::QuietErrors quiet_hdf5;
  h5::Id file = h5::create_file(path);
  const hid_t root = file.get();
  h5::write_attribute(root, "version", version_string, params.output);
  h5::write_attribute(root, "action", to_string(params.action), params.output);
  h5::write_attribute(root, "level", table.level, params.output);
  for (const auto& [item, value] : table.header) {
    std::string name = item;
    for (char& c : name)
      if (c == '-') c = '_';
    char* end = nullptr;
    const double numeric = std::strtod(value.c_str(), &end);
    if (!is_text_item(item) && !value.empty() && end != nullptr && *end == '\0')
      h5::write_attribute(root, name, numeric, params.output);
    else
      h5::write_attribute(root, name, value, params.output);
  }
  for (const Column& c : table.columns) {
    const std::string name = table.group + "/" + c.name;
    const std::vector<hsize_t> dims = {static_cast<hsize_t>(c.values.size())};
    if (c.integer) {
      std::vector<long long> values(c.values.begin(), c.values.end());
      h5::write_dataset(root, name, values.data(), dims, H5T_STD_I64LE, params.output);
    } else {
      h5::write_dataset(root, name, c.values.data(), dims, H5T_IEEE_F64LE, params.output);
    }
  }
  h5::close_file(file, params.output);
}

// Writes the table, text or HDF5 by the output's name, through a temporary file renamed into place
// when complete (docs/conventions.md: Command line).
void write_table(const TheoryParams& params, const Table& table) {
  ensure_can_write(params.output, params.overwrite);
  TemporaryOutput temporary(params.output);
  if (params.hdf5_output())
    write_hdf5_table(params, table, temporary.path());
  else
    write_text_table(params, table, temporary.path());
  temporary.commit();
}

void run_summary(const TheoryParams& params) {
  const LinearPower power = make_power(params);
  std::string text;
  for (const auto& [name, value] : describe_model(power, *params.z)) text += name + ": " + value + "\n";
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

std::vector<double> log_spaced_k(const TheoryParams& params) {
  const int nk = *params.nk;
  const double ln_min = std::log(*params.kmin), ln_max = std::log(*params.kmax);
  std::vector<double> k(static_cast<std::size_t>(nk));
  for (int i = 0; i < nk; ++i)
    // Both ends exactly as given: the last point is kmax itself, not exp(log(kmax)).
    k[static_cast<std::size_t>(i)] = i == 0        ? *params.kmin
                                     : i == nk - 1 ? *params.kmax
                                                   : std::exp(ln_min + (ln_max - ln_min) * i / (nk - 1));
  return k;
}

// Collective: rank r evaluates the one-loop terms at k[i] for i ≡ r (mod ranks) (the cost grows with
// k, so interleaving balances it); the results are summed onto rank 0, where every other entry is 0.
std::vector<OneLoopPowerTerms> one_loop_terms(const TheoryParams& params, const std::vector<double>& k,
                                              MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  constexpr int kTerms = 4;
  std::vector<double> local(k.size() * kTerms, 0.0), total(k.size() * kTerms, 0.0);
  collective_try(comm, [&] {
    const LinearPower power = make_power(params);
    const OneLoopPowerModel model(power, *params.z, params.fnl.value_or(0.0), params.primordial, k.back(),
                                  params.loop_resolution);
    for (std::size_t i = static_cast<std::size_t>(rank); i < k.size(); i += static_cast<std::size_t>(ranks)) {
      const OneLoopPowerTerms terms = model.evaluate(k[i]);
      local[kTerms * i] = terms.P_lin;
      local[kTerms * i + 1] = terms.P22;
      local[kTerms * i + 2] = terms.P13;
      local[kTerms * i + 3] = terms.P12;
    }
  });
  MPI_Reduce(local.data(), total.data(), static_cast<int>(total.size()), MPI_DOUBLE, MPI_SUM, 0, comm);
  std::vector<OneLoopPowerTerms> terms(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    terms[i].P_lin = total[kTerms * i];
    terms[i].P22 = total[kTerms * i + 1];
    terms[i].P13 = total[kTerms * i + 2];
    terms[i].P12 = total[kTerms * i + 3];
    terms[i].P_1loop = terms[i].P_lin + terms[i].P22 + terms[i].P13 + terms[i].P12;  // docs/conventions.md: Theory
  }
  return terms;
}

bool has_triangle(const TriangleSides& t) {
  return t.k1 > 0 && t.k2 > 0 && t.k3 > 0 && std::isfinite(t.k1 + t.k2 + t.k3);
}

// Kaiser's P_ell of the linear spectrum at z for every order of kMultipoleOrders (redshift_space.hpp).
void add_kaiser_columns(Table& table, const LinearPower& power, double z, const std::vector<double>& k) {
  const double f = power.background().growth_rate(z);
  for (const int ell : kMultipoleOrders) {
    std::vector<double> values;
    for (const double ki : k) values.push_back(kaiser_multipole(ell, power.linear(ki, z), f));
    table.columns.push_back({power_multipole_name(ell), std::move(values)});
  }
  table.header.emplace_back("note_rsd",
                            "Pl: Kaiser multipoles (2l+1)/2 int dmu (1 + f mu^2)^2 P_lin L_l(mu), 0 for l > 4");
}

// The redshift-space multipole columns, named and ordered as a measurement's: for each order of
// kMultipoleOrders, ell = 0 once (the same on every leg), every other ell on legs 1, 2, 3 (the sides
// k1, k2, k3 of each row).
void add_rsd_columns(Table& table, const TreeLevelModel& real_space, const LinearPower& power, double z,
                     const std::vector<TriangleSides>& tri) {
  const RedshiftSpaceTreeModel model(real_space, power, z);
  const std::size_t first = table.columns.size();
  for (const int ell : kMultipoleOrders)
    for (int j = 0; j < multipole_legs(ell); ++j)
      table.columns.push_back({bispectrum_multipole_name(ell, j), {}});
  for (const TriangleSides& t : tri) {
    const bool closes = has_triangle(t);
    const RedshiftSpaceBispectrum b = closes ? model.multipoles(t) : RedshiftSpaceBispectrum{};
    std::size_t c = first;
    for (std::size_t o = 0; o < kMultipoleOrders.size(); ++o)
      for (int j = 0; j < multipole_legs(kMultipoleOrders[o]); ++j)
        table.columns[c++].values.push_back(closes ? b.B[o][static_cast<std::size_t>(j)] : std::nan(""));
  }
  table.header.emplace_back("note_rsd",
                            "Bl_j = (2l+1) <B_s L_l(mu_j)> over the triangle's orientation, B_s the tree-level "
                            "redshift-space bispectrum (SCF99 Z1, Z2, with Z1^3 B0), mu_j = cosine of leg j with "
                            "the line of sight");
}

// Collective (the one-loop terms are spread over the ranks); rank 0 writes.
void run_power(const TheoryParams& params, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::vector<double> k = log_spaced_k(params);
  std::vector<OneLoopPowerTerms> loop;
  if (params.one_loop) loop = one_loop_terms(params, k, comm);
  collective_try(comm, [&] {
    if (rank != 0) return;
    const LinearPower power = make_power(params);
    const double z = *params.z;
    Table table{"power", params.one_loop ? "one loop" : "tree level", describe_model(power, z), {}};
    // fnl and template enter P12 only, but are recorded for every table (docs/conventions.md: Theory output attributes).
    table.header.emplace_back("fnl", short_number(params.fnl.value_or(0.0)));
    table.header.emplace_back("template", to_string(params.primordial));
    table.columns = {{"k", k}, {"P_lin", {}}, {"P_nowiggle", {}}};
    for (const double ki : k) {
      table.columns[1].values.push_back(power.linear(ki, z));
      table.columns[2].values.push_back(power.no_wiggle(ki, z));
    }
    if (params.one_loop) {
      table.columns.push_back({"P22", {}});
      table.columns.push_back({"P13", {}});
      table.columns.push_back({"P12", {}});
      table.columns.push_back({"P_1loop", {}});
      for (const OneLoopPowerTerms& t : loop) {
        table.columns[3].values.push_back(t.P22);
        table.columns[4].values.push_back(t.P13);
        table.columns[5].values.push_back(t.P12);
        table.columns[6].values.push_back(t.P_1loop);
      }
      table.header.emplace_back("loop_resolution", std::to_string(params.loop_resolution));
      table.header.emplace_back("note", "P_1loop = P_lin + P22 + P13 + P12; SPT with P_lin (wiggles) at z");
    }
    if (params.rsd) add_kaiser_columns(table, power, z, k);
    table.header.emplace_back("units", "k in h/Mpc, P in (Mpc/h)^3");
    write_table(params, table);
  });
}

// The columns B0 B112 B_tree B_sc01 B_tree_nowiggle of one triangle (NaN without a triangle).
void add_prediction(std::vector<Column>& columns, std::size_t first, const TreeLevelBispectrum& b) {
  const double values[5] = {b.B0, b.B112, b.B_tree, b.B_sc01, b.B_tree_nowiggle};
  for (std::size_t j = 0; j < 5; ++j) columns[first + j].values.push_back(values[j]);
}

std::vector<Column> prediction_columns() {
  return {{"B0", {}}, {"B112", {}}, {"B_tree", {}}, {"B_sc01", {}}, {"B_tree_nowiggle", {}}};
}

// The one-loop columns (docs/conventions.md: Theory) after the tree-level ones, in this order.
constexpr int kLoopColumns = 12;
const char* const kLoopColumnNames[kLoopColumns] = {"B222",   "B123I",   "B123II", "B114",
                                                    "B112II", "B122I",   "B122II", "B113I",
                                                    "B113II", "B_1loop", "Q_tree", "Q_1loop"};

void loop_values(const OneLoopBispectrumResult& r, double* out) {
  const OneLoopBispectrumTerms& l = r.loop;
  const double values[kLoopColumns] = {l.B222,   l.B123I, l.B123II, l.B114,    l.B112II, l.B122I,
                                       l.B122II, l.B113I, l.B113II, r.B_1loop, r.Q_tree, r.Q_1loop};
  for (int j = 0; j < kLoopColumns; ++j) out[j] = values[j];
}

// Collective: the one-loop columns of every triangle, rank r evaluating the rows i ≡ r (mod ranks)
// and rank 0 gathering them (NaN for rows without a triangle). Rank 0 prints a progress line on
// stderr about every 10 s. `where` names the input in errors.
bool same_triangles(const std::vector<TriangleSides>& a, const std::vector<TriangleSides>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const TriangleSides& x, const TriangleSides& y) {
           return x.k1 == y.k1 && x.k2 == y.k2 && x.k3 == y.k3;
         });
}

std::vector<double> one_loop_bispectrum_rows(const TheoryParams& params,
                                             const std::vector<TriangleSides>& tri, double z, double fnl,
                                             double k_ir, const std::string& where, MPI_Comm comm,
                                             OneLoopIntegralCache* cache) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::size_t n = tri.size();
  std::vector<double> local(n * kLoopColumns, 0.0), total(n * kLoopColumns, 0.0);
  // The same on every rank: the triangles and settings are.
  const bool reuse = cache && cache->filled && cache->fnl == fnl && cache->k_ir == k_ir &&
                     cache->resolution == params.loop_resolution && cache->ranks == ranks &&
                     same_triangles(cache->triangles, tri);
  if (cache && !reuse) {
    *cache = OneLoopIntegralCache{false, z, fnl, k_ir, params.loop_resolution, ranks, tri, {}};
    cache->integrals.resize(n);
  }
  collective_try(comm, [&] {
    double k_max = 0;
    for (const TriangleSides& t : tri)
      if (has_triangle(t)) k_max = std::max({k_max, t.k1, t.k2, t.k3});
    if (k_max == 0) return;
    const LinearPower power = make_power(params);
    const OneLoopBispectrumModel model(power, z, fnl, k_max, k_ir, params.loop_resolution);
    double d_ratio = 1;
    if (reuse) {
      d_ratio = power.background().growth_factor(z) / power.background().growth_factor(cache->z);
      if (rank == 0 && !params.quiet)
        std::fprintf(stderr, "theory bispectrum: one loop, the 3-D integrals of z = %g scaled by (D(z)/D(%g))^n\n",
                     cache->z, cache->z);
    }
    const double start = MPI_Wtime();
    double last_report = start;
    std::size_t done = 0;
    const std::size_t mine =
        (n + static_cast<std::size_t>(ranks - rank) - 1) / static_cast<std::size_t>(ranks);
    for (std::size_t i = static_cast<std::size_t>(rank); i < n; i += static_cast<std::size_t>(ranks)) {
      double* out = &local[kLoopColumns * i];
      if (!has_triangle(tri[i])) {
        for (int j = 0; j < kLoopColumns; ++j) out[j] = std::nan("");
      } else {
        try {
          if (reuse) {
            loop_values(model.evaluate(tri[i], growth_scaled(cache->integrals[i], d_ratio)), out);
          } else {
            const OneLoopBispectrumTerms integrals = model.integrals(tri[i]);
            if (cache) cache->integrals[i] = integrals;
            loop_values(model.evaluate(tri[i], integrals), out);
          }
        } catch (const Error& e) {
          throw Error(where, "triangle " + std::to_string(i) + ": " + e.what());
        }
      }
      ++done;
      const double now = MPI_Wtime();
      if (rank == 0 && !params.quiet && !reuse && (now - last_report > 10 || done == mine)) {
        last_report = now;
        std::fprintf(stderr, "theory bispectrum: one loop, %zu/%zu triangles on rank 0 (%d ranks), %.1f s\n",
                     done, mine, ranks, now - start);
      }
    }
  });
  if (cache && !reuse) cache->filled = true;
  MPI_Reduce(local.data(), total.data(), static_cast<int>(total.size()), MPI_DOUBLE, MPI_SUM, 0, comm);
  return total;
}

void add_loop_columns(Table& table, const std::vector<double>& rows) {
  const std::size_t first = table.columns.size();
  for (const char* name : kLoopColumnNames) table.columns.push_back({name, {}});
  const std::size_t n = rows.size() / kLoopColumns;
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < kLoopColumns; ++j)
      table.columns[first + j].values.push_back(rows[kLoopColumns * i + j]);
}

void add_loop_header(const TheoryParams& params, Table& table, double k_ir, const std::string& k_ir_source) {
  table.level = "one loop";
  table.header.emplace_back("kir", short_number(k_ir));
  table.header.emplace_back("kir_source", k_ir_source);
  table.header.emplace_back("loop_resolution", std::to_string(params.loop_resolution));
  table.header.emplace_back("note_1loop",
                            "B_1loop = B_tree + B222 + B123I + B123II + B114 + B112II + B122I + B122II + "
                            "B113I + B113II (paper eq. 16); Q_tree = B_tree/S, S = P1P2 + P1P3 + P2P3 "
                            "(P_lin); Q_1loop = (B_tree + loop)/S - B_tree S'/S^2, S' the one-loop change "
                            "of S with P22 + P13 + P12; B112II has internal P_phi cut below kir");
}

// Collective: the bin averages of every row of the --from file (binned_tree_level.hpp). Every rank
// reads the bins; a failure there is everyone's before the collective sums start.
BinnedTreeLevel bin_averaged_rows(const TheoryParams& params, const EffectiveTriangles& file, double z, double fnl,
                                  PrimordialTemplate shape, MPI_Comm comm) {
  MeasuredBins bins;
  std::unique_ptr<LinearPower> power;
  collective_try(comm, [&] {
    bins = read_measured_bins(params.from, file);
    power = std::make_unique<LinearPower>(make_power(params));
  });
  BinnedTreeLevel rows =
      bin_averaged_tree_level(*power, z, fnl, shape, bins.binning, bins.triangles, comm);
  // The rows the file has no triangle for (B0 is NaN there too).
  for (std::size_t r = 0; r < file.size(); ++r)
    if (!has_triangle({file.k1_eff[r], file.k2_eff[r], file.k3_eff[r]})) rows.B0[r] = rows.B112[r] = std::nan("");
  return rows;
}

// Collective: every rank reads the triangles; the one-loop columns are shared out, rank 0 writes.
void run_bispectrum(const TheoryParams& params, MPI_Comm comm, OneLoopIntegralCache* loop_cache) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  Table table{"bispectrum", "tree level", {}, {}};
  std::vector<TriangleSides> tri;
  double z = 0, fnl = 0, k_ir = 0;
  PrimordialTemplate shape = params.primordial;
  std::string k_ir_source;
  EffectiveTriangles file;
  collective_try(comm, [&] {
    if (!params.from.empty()) {
      file = read_effective_triangles(params.from);
      z = params.z ? *params.z : file.redshift;
      fnl = params.fnl ? *params.fnl : file.fnl.value_or(0.0);
      if (!params.primordial_given) shape = file.fnl_template;
      for (std::size_t r = 0; r < file.size(); ++r)
        tri.push_back({file.k1_eff[r], file.k2_eff[r], file.k3_eff[r]});
    } else {
      tri = read_triangle_table(params.triangles);
      z = *params.z;
      fnl = params.fnl.value_or(0.0);
    }
    if (!params.one_loop) return;
    // Its non-Gaussian terms (B112II, B122, B113: docs/conventions.md: Theory) are written for the local
    // kernel and trispectrum only (paper eq. 3); the one-loop P12 exists for every template.
    if (shape != PrimordialTemplate::local)
      throw Error(params.from,
                  std::string("has fnl_template = ") + to_string(shape) +
                      ": the one-loop bispectrum exists for local fNL only; drop --one-loop for the "
                      "tree level of this template");
    if (params.kir) {
      k_ir = *params.kir;
      k_ir_source = "--kir";
    } else if (file.box_size) {
      k_ir = 2 * 3.141592653589793 / *file.box_size;  // k_f of the measured box (docs/conventions.md: Units and Fourier convention)
      k_ir_source = "k_f = 2 pi / box_size of --from";
    } else if (fnl == 0) {
      k_ir = 0;  // every non-Gaussian term vanishes: no cutoff needed (docs/conventions.md: Theory)
      k_ir_source = "none needed at fNL = 0 (B112II vanishes)";
    } else {
      throw Error("--kir", params.from.empty() ? "is required with --one-loop --triangles when fNL is not 0"
                                               : params.from + " has no box_size attribute: give --kir");
    }
  });
  std::vector<double> loop;
  if (params.one_loop)
    loop = one_loop_bispectrum_rows(params, tri, z, fnl, k_ir,
                                    params.from.empty() ? params.triangles : params.from, comm, loop_cache);
  BinnedTreeLevel binned;
  if (params.bin_average) binned = bin_averaged_rows(params, file, z, fnl, shape, comm);
  collective_try(comm, [&] {
    if (rank != 0) return;
    const LinearPower power = make_power(params);
    const TreeLevelModel model(power, z, fnl, shape);
    if (!params.from.empty()) {
      table.columns = {{"i1", {}, true}, {"i2", {}, true}, {"i3", {}, true},
                       {"k1", {}},       {"k2", {}},       {"k3", {}}};
      for (Column& c : prediction_columns()) table.columns.push_back(std::move(c));
      TreeLevelBispectrum no_triangle;
      no_triangle.B0 = no_triangle.B112 = no_triangle.B_tree = no_triangle.B_sc01 =
          no_triangle.B_tree_nowiggle = std::nan("");
      for (std::size_t r = 0; r < file.size(); ++r) {
        const TriangleSides& t = tri[r];
        const double row_start[6] = {static_cast<double>(file.i1[r]),
                                     static_cast<double>(file.i2[r]),
                                     static_cast<double>(file.i3[r]),
                                     t.k1,
                                     t.k2,
                                     t.k3};
        for (std::size_t j = 0; j < 6; ++j) table.columns[j].values.push_back(row_start[j]);
        // A shell triple without fundamental triangles has no effective triangle: no prediction.
        try {
          add_prediction(table.columns, 6, has_triangle(t) ? model.evaluate(t) : no_triangle);
        } catch (const Error& e) {
          throw Error(params.from, "bispectrum row " + std::to_string(r) + ": " + e.what());
        }
      }
      table.header = describe_model(power, z);
      table.header.emplace_back("fnl", short_number(fnl));
      table.header.emplace_back("template", to_string(shape));
      table.header.emplace_back("from", params.from);
      table.header.emplace_back("from_kind", file.kind);
      if (file.n_realizations)
        table.header.emplace_back("n_realizations", std::to_string(*file.n_realizations));
      if (file.fnl) table.header.emplace_back("measurement_fnl", short_number(*file.fnl));
      table.header.emplace_back("measurement_redshift", short_number(file.redshift));
      table.header.emplace_back("note", "k1 k2 k3 are the effective sides k1_eff k2_eff k3_eff of each row");
      if (params.bin_average) {
        std::vector<double> tree(binned.B0.size());
        for (std::size_t r = 0; r < tree.size(); ++r) tree[r] = binned.B0[r] + binned.B112[r];
        table.columns.push_back({"B0_bin", binned.B0});
        table.columns.push_back({"B112_bin", binned.B112});
        table.columns.push_back({"B_tree_bin", std::move(tree)});
        table.header.emplace_back("note_bin",
                                  "B0_bin, B112_bin, B_tree_bin = B0, B112, B_tree averaged over the "
                                  "fundamental triangles of each row's bins (B0, B112, B_tree are at the "
                                  "effective triangle)");
      }
    } else {
      table.columns = {{"k1", {}}, {"k2", {}}, {"k3", {}}};
      for (Column& c : prediction_columns()) table.columns.push_back(std::move(c));
      for (const TriangleSides& t : tri) {
        table.columns[0].values.push_back(t.k1);
        table.columns[1].values.push_back(t.k2);
        table.columns[2].values.push_back(t.k3);
        add_prediction(table.columns, 3, model.evaluate(t));
      }
      table.header = describe_model(power, z);
      table.header.emplace_back("fnl", short_number(fnl));
      table.header.emplace_back("template", to_string(shape));
      table.header.emplace_back("triangles", params.triangles);
    }
    table.header.emplace_back("units",
                              "k in h/Mpc, B in (Mpc/h)^6; B_sc01 is for Gaussian initial conditions; "
                              "B_tree_nowiggle = B0 + B112 with the no-wiggle linear spectrum");
    if (params.rsd) add_rsd_columns(table, model, power, z, tri);
    if (params.one_loop) {
      add_loop_columns(table, loop);
      add_loop_header(params, table, k_ir, k_ir_source);
    }
    write_table(params, table);
  });
}

}  // namespace

void run_theory(const TheoryParams& params, MPI_Comm comm, OneLoopIntegralCache* loop_cache) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (params.action == TheoryAction::power) {
    run_power(params, comm);
    return;
  }
  if (params.action == TheoryAction::bispectrum) {
    run_bispectrum(params, comm, loop_cache);
    return;
  }
  // Rank 0 does the (sub-second) tree-level work; collective_try turns its failure into everyone's.
  collective_try(comm, [&] {
    if (rank != 0) return;
    run_summary(params);
  });
}

}  // namespace bispec
