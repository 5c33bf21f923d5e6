// `bispec measure` options: flags and INI files into MeasureParams, validate(), as_attributes().
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bispec/cli/options.hpp"
#include "bispec/core/error.hpp"
#include "bispec/pipeline/measure_params.hpp"
#include "error_of.hpp"

namespace bispec {
namespace {

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

using testing::error_of;

Error parse_error(const Args& args) {
  return error_of([&] { parse_measure_args(args); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class OptionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bispec_options_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_file(const std::string& name, const std::string& contents) const {
    std::ofstream(path(name)) << contents;
    return path(name);
  }
  // Parameters that pass validate(), with outputs in the test's own directory.
  MeasureParams valid_params() const {
    MeasureParams p;
    p.input = path("snap_005");
    p.output = path("bk.h5");
    p.ngrid = 64;
    return p;
  }

  fs::path dir_;
};

TEST_F(OptionsTest, DefaultsWithoutFlags) {
  const MeasureParams p = parse_measure_args({});
  const MeasureParams defaults;
  EXPECT_EQ(p.as_attributes(), defaults.as_attributes());
  EXPECT_EQ(p.mas, MassAssignment::CIC);
  EXPECT_EQ(p.dk, 3);
  EXPECT_EQ(p.ptypes, std::vector<int>{1});
  EXPECT_FALSE(p.deconvolve.has_value());
}

TEST_F(OptionsTest, FlagsFillTheStruct) {
  const MeasureParams p = parse_measure_args({"--input",
                                              "snap_005",
                                              "--format",
                                              "gadget-hdf5",
                                              "--dataset",
                                              "delta",
                                              "--mesh-kind",
                                              "density",
                                              "--ngrid",
                                              "256",
                                              "--box",
                                              "1600",
                                              "--mas",
                                              "tsc",
                                              "--interlace",
                                              "--no-deconvolve",
                                              "--dk",
                                              "2.5",
                                              "--kmin",
                                              "0.01",
                                              "--kmax",
                                              "0.3",
                                              "--open-triangles",
                                              "--allow-aliasing",
                                              "--length-unit",
                                              "kpc",
                                              "--shot-noise",
                                              "none",
                                              "--ptype",
                                              "1,0,4",
                                              "--fnl",
                                              "-100",
                                              "--seed",
                                              "42",
                                              "--output",
                                              "bk.h5",
                                              "--text",
                                              "bk.txt",
                                              "--overwrite",
                                              "--quiet",
                                              "--precision",
                                              "double",
                                              "--threads",
                                              "8",
                                              "--cache-dir",
                                              "/tmp/c",
                                              "--memory-budget",
                                              "3.5"});
  EXPECT_EQ(p.input, "snap_005");
  EXPECT_EQ(p.format, InputFormat::GadgetHdf5);
  EXPECT_EQ(p.dataset, "delta");
  EXPECT_EQ(p.mesh_kind, MeshKind::Density);
  EXPECT_EQ(p.ngrid, 256);
  EXPECT_EQ(p.box, 1600.0);
  EXPECT_EQ(p.mas, MassAssignment::TSC);
  EXPECT_TRUE(p.interlace);
  ASSERT_TRUE(p.deconvolve.has_value());
  EXPECT_FALSE(*p.deconvolve);
  EXPECT_EQ(p.dk, 2.5);
  EXPECT_EQ(p.kmin, 0.01);
  EXPECT_EQ(p.kmax, 0.3);
  EXPECT_TRUE(p.open_triangles);
  EXPECT_TRUE(p.allow_aliasing);
  EXPECT_EQ(p.length_unit, LengthUnit::Kpc);
  EXPECT_EQ(p.shot_noise, ShotNoiseMode::None);
  EXPECT_EQ(p.ptypes, (std::vector<int>{0, 1, 4}));
  ASSERT_TRUE(p.fnl.has_value());
  EXPECT_EQ(*p.fnl, -100.0);
  ASSERT_TRUE(p.seed.has_value());
  EXPECT_EQ(*p.seed, 42);
  EXPECT_EQ(p.output, "bk.h5");
  EXPECT_EQ(p.text, "bk.txt");
  EXPECT_TRUE(p.overwrite);
  EXPECT_TRUE(p.quiet);
  EXPECT_EQ(p.precision, Precision::Double);
  EXPECT_EQ(p.threads, 8);
  EXPECT_EQ(p.cache_dir, "/tmp/c");
  EXPECT_EQ(p.memory_budget_gb, 3.5);
  EXPECT_TRUE(p.config_file.empty());
}

TEST_F(OptionsTest, EqualsFormAndSwitchValues) {
  const MeasureParams p = parse_measure_args({"--ngrid=128", "--mas=PCS", "--interlace=no", "--deconvolve",
                                              "--fnl=+100", "--dk=1e0", "--ptype=all", "--quiet=1"});
  EXPECT_EQ(p.ngrid, 128);
  EXPECT_EQ(p.mas, MassAssignment::PCS);
  EXPECT_FALSE(p.interlace);
  EXPECT_EQ(p.deconvolve, std::optional<bool>(true));
  EXPECT_EQ(p.fnl, std::optional<double>(100.0));
  EXPECT_EQ(p.dk, 1.0);
  EXPECT_EQ(p.ptypes, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(p.quiet);
  // The last of two flags wins; --deconvolve=auto restores the per-input default.
  const MeasureParams q =
      parse_measure_args({"--ngrid", "16", "--ngrid", "32", "--no-deconvolve", "--deconvolve=auto"});
  EXPECT_EQ(q.ngrid, 32);
  EXPECT_FALSE(q.deconvolve.has_value());
}

TEST_F(OptionsTest, IniFileValuesAndFlagOverride) {
  const std::string ini = write_file("run.ini",
                                     "# bispec measure settings\n"
                                     "; another comment style\n"
                                     "[measure]\n"
                                     "input  = \"my snaps/snap_005\"  # quoted: keeps the space\n"
                                     "ngrid = 128\n"
                                     "mas = tsc ; inline comment\n"
                                     "interlace = yes\n"
                                     "deconvolve = false\r\n"
                                     "\n"
                                     "   dk=2\n"
                                     "output = out/run#3.h5\n"
                                     "ptype = 0, 1\n");
  const MeasureParams from_file = parse_measure_args({"--config", ini});
  EXPECT_EQ(from_file.input, "my snaps/snap_005");
  EXPECT_EQ(from_file.ngrid, 128);
  EXPECT_EQ(from_file.mas, MassAssignment::TSC);
  EXPECT_TRUE(from_file.interlace);
  EXPECT_EQ(from_file.deconvolve, std::optional<bool>(false));
  EXPECT_EQ(from_file.dk, 2.0);
  EXPECT_EQ(from_file.output, "out/run#3.h5");  // '#' not after whitespace is part of the value
  EXPECT_EQ(from_file.ptypes, (std::vector<int>{0, 1}));
  EXPECT_EQ(from_file.config_file, ini);

  // Flags override the file wherever --config stands on the command line.
  const MeasureParams overridden =
      parse_measure_args({"--ngrid", "64", "--config=" + ini, "--interlace=false"});
  EXPECT_EQ(overridden.ngrid, 64);
  EXPECT_FALSE(overridden.interlace);
  EXPECT_EQ(overridden.mas, MassAssignment::TSC);  // untouched by flags: from the file
}

TEST_F(OptionsTest, IniWithoutSectionHeader) {
  const std::string ini = write_file("plain.ini", "ngrid = 32\nshot-noise = poisson\n");
  const MeasureParams p = parse_measure_args({"--config", ini});
  EXPECT_EQ(p.ngrid, 32);
  EXPECT_EQ(p.shot_noise, ShotNoiseMode::Poisson);
}

TEST_F(OptionsTest, UnknownFlagRejected) {
  const Error e = parse_error({"--input", "x", "--bogus", "3"});
  EXPECT_EQ(e.where(), "--bogus");
  EXPECT_TRUE(contains(e.what(), "unknown option")) << e.what();
  const Error typo = parse_error({"--ngird", "64"});
  EXPECT_EQ(typo.where(), "--ngird");
  EXPECT_TRUE(contains(typo.what(), "did you mean --ngrid?")) << typo.what();
  EXPECT_EQ(parse_error({"-n", "4"}).where(), "-n");
  EXPECT_EQ(parse_error({"--input", "a", "b"}).where(), "b");  // a stray positional argument
}

TEST_F(OptionsTest, UnknownIniKeyRejectedWithFileAndLine) {
  const std::string ini = write_file("bad.ini", "[measure]\nngrid = 64\nngird = 64\n");
  const Error e = parse_error({"--config", ini});
  EXPECT_EQ(e.where(), ini + ":3");
  EXPECT_TRUE(contains(e.what(), "unknown key 'ngird'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "did you mean ngrid?")) << e.what();
  EXPECT_EQ(parse_error({"--config", write_file("dash.ini", "--ngrid = 4\n")}).where(),
            path("dash.ini") + ":1");
}

TEST_F(OptionsTest, MalformedIniLinesRejectedWithFileAndLine) {
  const auto where_of = [&](const std::string& contents) {
    return parse_error({"--config", write_file("x.ini", contents)}).where();
  };
  const std::string at2 = path("x.ini") + ":2";
  EXPECT_EQ(where_of("ngrid = 4\njust words\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\n[ics]\nseed = 1\n"), path("x.ini") + ":3");  // another subcommand's section
  EXPECT_EQ(where_of("ngrid = 4\n[measure\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\nngrid = 8\n"), at2);  // a duplicate key is a mistake in a file
  EXPECT_EQ(where_of("ngrid = 4\nbox =\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\nbox = # none\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\n= 3\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\ninput = \"open\n"), at2);
  EXPECT_EQ(where_of("ngrid = 4\nconfig = other.ini\n"), at2);
  const Error bad_number = parse_error({"--config", write_file("n.ini", "\n\nngrid = 12abc\n")});
  EXPECT_EQ(bad_number.where(), path("n.ini") + ":3");
  EXPECT_TRUE(contains(bad_number.what(), "ngrid")) << bad_number.what();
  EXPECT_TRUE(contains(bad_number.what(), "'12abc'")) << bad_number.what();
}

TEST_F(OptionsTest, ConfigFileProblems) {
  const Error missing = parse_error({"--config", path("none.ini")});
  EXPECT_EQ(missing.where(), path("none.ini"));
  EXPECT_EQ(parse_error({"--config", dir_.string()}).where(), dir_.string());
  const std::string ini = write_file("a.ini", "ngrid = 4\n");
  EXPECT_EQ(parse_error({"--config", ini, "--config", ini}).where(), "--config");
}

TEST_F(OptionsTest, MissingValues) {
  EXPECT_EQ(parse_error({"--ngrid"}).where(), "--ngrid");
  EXPECT_EQ(parse_error({"--ngrid="}).where(), "--ngrid");
  const Error forgotten = parse_error({"--input", "--ngrid", "64"});
  EXPECT_EQ(forgotten.where(), "--input");
  EXPECT_TRUE(contains(forgotten.what(), "needs a value")) << forgotten.what();
}

TEST_F(OptionsTest, MalformedNumbers) {
  for (const std::string bad : {"12abc", "1.5", "", " 64", "0x40", "abc", "99999999999"}) {
    const Error e = parse_error({"--ngrid=" + bad});
    EXPECT_EQ(e.where(), "--ngrid") << bad;
  }
  for (const std::string bad : {"1.5.2", "3x", "nan", "inf", "1e999", "--", "+-1", "1,5"}) {
    const Error e = parse_error({"--dk=" + bad});
    EXPECT_EQ(e.where(), "--dk") << bad;
    EXPECT_TRUE(contains(e.what(), "'" + bad + "'")) << e.what();
  }
  EXPECT_EQ(parse_error({"--seed", "4.2"}).where(), "--seed");
  EXPECT_EQ(parse_error({"--interlace=maybe"}).where(), "--interlace");
  EXPECT_EQ(parse_error({"--ptype", "1,,2"}).where(), "--ptype");
  EXPECT_EQ(parse_error({"--ptype", "1,1"}).where(), "--ptype");
  EXPECT_EQ(parse_error({"--ptype", "gas"}).where(), "--ptype");
  EXPECT_EQ(parse_measure_args({"--kmax", "1e-1"}).kmax, 0.1);
  EXPECT_EQ(parse_measure_args({"--fnl", "-1.5e2"}).fnl, std::optional<double>(-150.0));
}

TEST_F(OptionsTest, BadEnumValuesListTheAllowedOnes) {
  const std::map<std::string, std::string> allowed = {
      {"--format", "auto, gadget-hdf5, gadget, mesh-hdf5"},
      {"--mesh-kind", "delta, density"},
      {"--mas", "ngp, cic, tsc, pcs"},
      {"--length-unit", "auto, mpc, kpc"},
      {"--shot-noise", "auto, poisson, none"},
      {"--precision", "single, double"},
  };
  for (const auto& [flag, names] : allowed) {
    const Error e = parse_error({flag, "bogus"});
    EXPECT_EQ(e.where(), flag);
    EXPECT_TRUE(contains(e.what(), "'bogus'")) << e.what();
    EXPECT_TRUE(contains(e.what(), names)) << e.what();
  }
}

TEST(MeasureParamsNames, ToStringAndParseAreInverse) {
  for (auto f : {InputFormat::Auto, InputFormat::GadgetHdf5, InputFormat::Gadget, InputFormat::MeshHdf5})
    EXPECT_EQ(parse_input_format(to_string(f)), f);
  for (auto m : {MassAssignment::NGP, MassAssignment::CIC, MassAssignment::TSC, MassAssignment::PCS})
    EXPECT_EQ(parse_mass_assignment(to_string(m)), m);
  for (auto s : {ShotNoiseMode::Auto, ShotNoiseMode::Poisson, ShotNoiseMode::None})
    EXPECT_EQ(parse_shot_noise_mode(to_string(s)), s);
  for (auto u : {LengthUnit::Auto, LengthUnit::Mpc, LengthUnit::Kpc})
    EXPECT_EQ(parse_length_unit(to_string(u)), u);
  for (auto k : {MeshKind::Delta, MeshKind::Density}) EXPECT_EQ(parse_mesh_kind(to_string(k)), k);
  for (auto p : {Precision::Single, Precision::Double}) EXPECT_EQ(parse_precision(to_string(p)), p);
  EXPECT_EQ(parse_mass_assignment("CIC"), MassAssignment::CIC);
  EXPECT_EQ(error_of([] { parse_precision("quad", "where"); }).where(), "where");
}

TEST_F(OptionsTest, ValidateAcceptsAConsistentSet) {
  EXPECT_NO_THROW(valid_params().validate());
  MeasureParams mesh = valid_params();
  mesh.ngrid = 0;
  mesh.format = InputFormat::MeshHdf5;  // a mesh brings its own size
  EXPECT_NO_THROW(mesh.validate());
}

TEST_F(OptionsTest, ValidateNamesTheOffendingOption) {
  const auto where_of = [&](void (*change)(MeasureParams&)) {
    MeasureParams p = valid_params();
    change(p);
    return error_of([&] { p.validate(); }).where();
  };
  EXPECT_EQ(where_of([](MeasureParams& p) { p.input.clear(); }), "--input");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.output.clear(); }), "--output");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ngrid = 63; }), "--ngrid");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ngrid = 2; }), "--ngrid");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ngrid = -64; }), "--ngrid");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ngrid = 0, p.format = InputFormat::GadgetHdf5; }), "--ngrid");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.box = -1; }), "--box");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.dk = 0; }), "--dk");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.dk = -3; }), "--dk");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.kmin = -0.1; }), "--kmin");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.kmax = -0.1; }), "--kmax");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.kmin = 0.2, p.kmax = 0.1; }), "--kmax");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ptypes = {1, 6}; }), "--ptype");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.ptypes.clear(); }), "--ptype");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.threads = -1; }), "--threads");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.memory_budget_gb = -2; }), "--memory-budget");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.output = p.input; }), "--output");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.text = p.input; }), "--text");
  EXPECT_EQ(where_of([](MeasureParams& p) { p.text = p.output; }), "--text");
}

TEST_F(OptionsTest, ValidateRefusesToOverwriteTheSnapshot) {
  MeasureParams p = valid_params();
  p.overwrite = true;
  for (const std::string piece : {"snap_005.hdf5", "snap_005.3.hdf5", "snap_005.0"}) {
    p.output = path(piece);
    EXPECT_EQ(error_of([&] { p.validate(); }).where(), "--output") << piece;
  }
  p.output = path("snap_005_bk.h5");
  EXPECT_NO_THROW(p.validate());
}

TEST_F(OptionsTest, ValidateKeepsExistingOutputsUnlessOverwrite) {
  MeasureParams p = valid_params();
  write_file("bk.h5", "old");
  const Error e = error_of([&] { p.validate(); });
  EXPECT_EQ(e.where(), p.output);
  EXPECT_STREQ(e.what(), "exists; use --overwrite to replace it");
  p.overwrite = true;
  EXPECT_NO_THROW(p.validate());

  fs::remove(p.output);
  MeasureParams t = valid_params();
  t.text = write_file("bk.txt", "old");
  EXPECT_EQ(error_of([&] { t.validate(); }).where(), t.text);
  t.overwrite = true;
  EXPECT_NO_THROW(t.validate());

  MeasureParams d = valid_params();
  d.output = path("no_such_dir/bk.h5");
  EXPECT_EQ(error_of([&] { d.validate(); }).where(), d.output);
  d.output = dir_.string();  // a directory is never replaced
  d.overwrite = true;
  EXPECT_EQ(error_of([&] { d.validate(); }).where(), d.output);
}

// One non-default value per option; the INI keys are the long flag names.
const std::vector<std::pair<std::string, std::string>> kOneChangePerOption = {
    {"input", "snap_007"},
    {"format", "mesh-hdf5"},
    {"dataset", "rho"},
    {"mesh-kind", "density"},
    {"ngrid", "512"},
    {"box", "1600"},
    {"mas", "pcs"},
    {"interlace", "true"},
    {"deconvolve", "true"},
    {"no-deconvolve", "true"},
    {"no-bispectrum", "true"},
    {"dk", "1.5"},
    {"kmin", "0.005"},
    {"kmax", "0.25"},
    {"open-triangles", "true"},
    {"allow-aliasing", "true"},
    {"length-unit", "mpc"},
    {"override-header", "true"},
    {"shot-noise", "poisson"},
    {"ptype", "0,1"},
    {"catalog", "subhalo"},
    {"weight", "mass"},
    {"mass-min", "1e12"},
    {"mass-max", "1e14"},
    {"columns", "position=Pos,weight=Mass"},
    {"fnl", "100"},
    {"seed", "7"},
    {"template", "equilateral"},
    {"fields-made-by", "Gadget-4"},
    {"output", "o.h5"},
    {"text", "o.txt"},
    {"shapes", "yes"},
    {"overwrite", "true"},
    {"quiet", "true"},
    {"precision", "double"},
    {"shell-grid", "full"},
    {"threads", "4"},
    {"cache-dir", "/c"},
    {"memory-budget", "1.25"},
    {"chunk-particles", "65536"},
    {"input2", "b.hdf5"},
    {"format2", "mesh-hdf5"},
    {"dataset2", "rho"},
    {"mesh-kind2", "density"},
    {"mas2", "tsc"},
    {"interlace2", "true"},
    {"shot-noise2", "none"},
    {"ptype2", "0"},
    {"catalog2", "subhalo"},
    {"weight2", "none"},
    {"mass-min2", "1e13"},
    {"mass-max2", "1e15"},
    {"columns2", "position=P"},
    {"input3", "c.hdf5"},
    {"format3", "gadget"},
    {"dataset3", "d"},
    {"mesh-kind3", "density"},
    {"mas3", "pcs"},
    {"interlace3", "true"},
    {"shot-noise3", "poisson"},
    {"ptype3", "2,3"},
    {"catalog3", "subhalo"},
    {"weight3", "mass"},
    {"mass-min3", "2e12"},
    {"mass-max3", "2e14"},
    {"columns3", "position=Q,weight=W"},
    {"combinations", "AAB,ABC"},
    {"los", "x"},
    {"multipoles", "0,2"},
    {"rsd-axis", "y"},
};

// A further input's own settings are checked like input A's, and the error names the numbered
// option; an input's catalogue options reach it through for_input.
TEST_F(OptionsTest, FurtherInputSettingsAreValidatedUnderTheirOwnNames) {
  MeasureParams p = parse_measure_args({"--input", "m.hdf5", "--input2", "fof_tab_001", "--ngrid", "16",
                                        "--mass-min2", "1e13", "--mass-max2", "1e12"});
  try {
    p.validate_settings();
    ADD_FAILURE() << "an upper mass cut below the lower one was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "--mass-max2");
  }
  p.more_inputs[0].mass_max = 1e15;
  EXPECT_NO_THROW(p.validate_settings());
  const MeasureParams b = p.for_input(1);
  EXPECT_EQ(b.mass_min, 1e13);
  EXPECT_EQ(b.mass_max, 1e15);
  EXPECT_EQ(p.for_input(0).mass_min, 0.0);
  // --ngrid is the run's, not input B's: its error keeps its name.
  MeasureParams odd = p;
  odd.ngrid = 15;
  try {
    odd.validate_settings();
    ADD_FAILURE() << "an odd --ngrid was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "--ngrid");
  }
}

// --rsd-axis all: every axis in turn, recorded as "all"; a later single axis replaces it; refused
// with --los and with several inputs; an unknown word names the option.
TEST_F(OptionsTest, RsdAxisAllAndItsRefusals) {
  MeasureParams p = parse_measure_args({"--input", "s.hdf5", "--ngrid", "16", "--rsd-axis", "ALL"});
  EXPECT_TRUE(p.rsd_all_axes);
  EXPECT_FALSE(p.rsd_axis.has_value());
  EXPECT_TRUE(p.in_redshift_space());
  EXPECT_NO_THROW(p.validate_settings());
  bool recorded = false;
  for (const auto& [key, value] : p.as_attributes())
    recorded = recorded || (key == "rsd-axis" && value == "all");
  EXPECT_TRUE(recorded);
  const MeasureParams y = parse_measure_args({"--rsd-axis", "all", "--rsd-axis", "y"});
  EXPECT_FALSE(y.rsd_all_axes);
  EXPECT_EQ(y.rsd_axis, 1);
  const auto where = [](MeasureParams q) {
    try {
      q.validate_settings();
    } catch (const Error& e) {
      return e.where();
    }
    return std::string("accepted");
  };
  MeasureParams with_los = p;
  with_los.los = 2;
  EXPECT_EQ(where(with_los), "--los");
  EXPECT_EQ(
      where(parse_measure_args({"--input", "a", "--input2", "b", "--ngrid", "16", "--rsd-axis", "all"})),
      "--rsd-axis");
  try {
    parse_measure_args({"--rsd-axis", "w"});
    ADD_FAILURE() << "--rsd-axis w was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "--rsd-axis");
    EXPECT_NE(e.message().find("x, y, z, all"), std::string::npos) << e.message();
  }
}

// --no-bispectrum (docs/conventions.md: Power only): the options that shape only the bispectrum are
// refused with it, named; their defaults, and every power option, are accepted.
TEST_F(OptionsTest, NoBispectrumRefusesBispectrumOptions) {
  const auto where = [](std::vector<std::string> args) {
    args.insert(args.end(), {"--input", "a", "--ngrid", "16", "--no-bispectrum"});
    try {
      parse_measure_args(args).validate_settings();
    } catch (const Error& e) {
      EXPECT_NE(e.message().find("not with --no-bispectrum"), std::string::npos) << e.message();
      return e.where();
    }
    return std::string("accepted");
  };
  EXPECT_FALSE(parse_measure_args({"--no-bispectrum"}).bispectrum);
  EXPECT_TRUE(MeasureParams().bispectrum);
  EXPECT_EQ(where({"--open-triangles"}), "--open-triangles");
  EXPECT_EQ(where({"--kmax", "0.1"}), "--kmax");
  EXPECT_EQ(where({"--allow-aliasing"}), "--allow-aliasing");
  EXPECT_EQ(where({"--shapes"}), "--shapes");
  EXPECT_EQ(where({"--shell-grid", "full"}), "--shell-grid");
  EXPECT_EQ(where({"--precision", "double"}), "--precision");
  EXPECT_EQ(where({"--input2", "b", "--combinations", "AAB"}), "--combinations");
  EXPECT_EQ(where({"--shell-grid", "auto", "--precision", "single", "--multipoles", "0,2", "--input2", "b",
                   "--memory-budget", "2", "--dk", "1"}),
            "accepted");
}

TEST_F(OptionsTest, AsAttributesCoversEveryOption) {
  // Every option of the help text is one of the list above (or --config), so the list is complete.
  std::set<std::string> documented;
  std::istringstream help(measure_options_help());
  for (std::string word; help >> word;)
    if (word.rfind("--", 0) == 0) documented.insert(word.substr(2));
  std::set<std::string> listed = {"config"};
  for (const auto& [key, value] : kOneChangePerOption) listed.insert(key);
  EXPECT_EQ(documented, listed);

  // Changing one option changes exactly one attribute.
  const auto defaults = MeasureParams().as_attributes();
  for (const auto& [key, value] : kOneChangePerOption) {
    const auto changed = parse_measure_args({"--" + key + "=" + value}).as_attributes();
    ASSERT_EQ(changed.size(), defaults.size());
    int differences = 0;
    for (std::size_t i = 0; i < defaults.size(); ++i) {
      if (changed[i] == defaults[i]) continue;
      ++differences;
      EXPECT_EQ(changed[i].first, key == "no-deconvolve" ? "deconvolve" : key);
    }
    EXPECT_EQ(differences, 1) << key;
  }
  const auto with_config =
      parse_measure_args({"--config", write_file("c.ini", "ngrid = 8\n")}).as_attributes();
  EXPECT_EQ(with_config.back(), std::make_pair(std::string("config"), path("c.ini")));
}

TEST_F(OptionsTest, AsAttributesReadBackThroughConfig) {
  Args args;
  for (const auto& [key, value] : kOneChangePerOption)
    if (key != "no-deconvolve") args.push_back("--" + key + "=" + value);
  const MeasureParams original = parse_measure_args(args);
  std::string ini = "[measure]\n";
  for (const auto& [key, value] : original.as_attributes())
    if (key != "config" && !value.empty()) ini += key + " = " + value + "\n";
  const MeasureParams reread = parse_measure_args({"--config", write_file("again.ini", ini)});
  auto expected = original.as_attributes();
  expected.back().second = path("again.ini");
  EXPECT_EQ(reread.as_attributes(), expected);
  const auto defaults = MeasureParams().as_attributes();
  const std::map<std::string, std::string> by_name(defaults.begin(), defaults.end());
  EXPECT_EQ(by_name.at("deconvolve"), "auto");  // unset: decided by the input kind
  EXPECT_EQ(by_name.at("fnl"), "");
}

}  // namespace
}  // namespace bispec
