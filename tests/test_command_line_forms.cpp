// The forms every subcommand's options take alike (docs/conventions.md: Command line): a switch alone,
// "--flag=no", "--flag no" and the INI line "flag = no"; --quiet in every subcommand.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "bispec/cli/combine_options.hpp"
#include "bispec/cli/evolve_options.hpp"
#include "bispec/cli/fisher_options.hpp"
#include "bispec/cli/ics_options.hpp"
#include "bispec/cli/options.hpp"
#include "bispec/cli/shapes_options.hpp"
#include "bispec/cli/suite_options.hpp"
#include "temp_dir_test.hpp"

namespace bispec {
namespace {

using Args = std::vector<std::string>;

// `parse(args + extra)` for each way of writing one switch, with what it must set.
template <class Parse, class Get>
void expect_switch_forms(const std::string& what, Parse parse, Get get, const Args& args, const std::string& flag) {
  const auto with = [&](const Args& extra) {
    Args all = args;
    all.insert(all.end(), extra.begin(), extra.end());
    return get(parse(all));
  };
  EXPECT_TRUE(with({"--" + flag})) << what;
  EXPECT_FALSE(with({"--" + flag + "=no"})) << what;
  EXPECT_FALSE(with({"--" + flag, "no"})) << what;
  EXPECT_FALSE(with({"--" + flag, "false"})) << what;
  EXPECT_TRUE(with({"--" + flag, "yes"})) << what;
  EXPECT_TRUE(with({"--" + flag + "=1"})) << what;
  // Another option after the switch is not its value.
  EXPECT_TRUE(with({"--" + flag, "--" + flag})) << what;
}

TEST(CommandLineForms, QuietInEverySubcommand) {
  const auto quiet_of = [](const auto& params) { return params.quiet; };
  expect_switch_forms("measure", parse_measure_args, quiet_of, {}, "quiet");
  expect_switch_forms("example", parse_example_args, quiet_of, {}, "quiet");
  expect_switch_forms("ics", parse_ics_args, quiet_of, {}, "quiet");
  expect_switch_forms("evolve", parse_evolve_args, quiet_of, {}, "quiet");
  expect_switch_forms("suite", parse_suite_args, quiet_of, {}, "quiet");
  expect_switch_forms("combine", parse_combine_args, quiet_of, {}, "quiet");
  expect_switch_forms("fisher", parse_fisher_args, quiet_of, {}, "quiet");
  expect_switch_forms("shapes", parse_shapes_args, quiet_of, {}, "quiet");
  for (const char* action : {"summary", "power", "bispectrum"})
    expect_switch_forms(std::string("theory ") + action, parse_theory_args, quiet_of, {action}, "quiet");
}

TEST(CommandLineForms, OnOffOptionsTakeTheSameForms) {
  expect_switch_forms("measure --interlace", parse_measure_args,
                      [](const MeasureParams& p) { return p.interlace; }, {}, "interlace");
  expect_switch_forms("measure --interlace2", parse_measure_args,
                      [](const MeasureParams& p) { return p.more_inputs[0].interlace.value_or(false); }, {},
                      "interlace2");
  expect_switch_forms("suite --interlace", parse_suite_args, [](const SuiteParams& p) { return p.interlace; }, {},
                      "interlace");
  expect_switch_forms("suite --minus-fnl", parse_suite_args, [](const SuiteParams& p) { return p.minus_fnl; }, {},
                      "minus-fnl");
  expect_switch_forms("suite --one-loop", parse_suite_args, [](const SuiteParams& p) { return p.one_loop; }, {},
                      "one-loop");
  expect_switch_forms("combine --tables", parse_combine_args, [](const CombineParams& p) { return p.tables; },
                      {}, "tables");
  expect_switch_forms("theory power --one-loop", parse_theory_args,
                      [](const TheoryParams& p) { return p.one_loop; }, {"power"}, "one-loop");
}

// Positional members after a switch stay members: only a boolean word is taken as its value.
TEST(CommandLineForms, SwitchBeforeAFileLeavesTheFile) {
  const CombineParams c = parse_combine_args({"--output", "z.h5", "--overwrite", "a.h5", "b.h5"});
  EXPECT_TRUE(c.overwrite);
  EXPECT_EQ(c.inputs, (std::vector<std::string>{"a.h5", "b.h5"}));
  const FisherParams f = parse_fisher_args({"--output", "f", "--quiet", "no", "suite"});
  EXPECT_FALSE(f.quiet);
  EXPECT_EQ(f.inputs, (std::vector<std::string>{"suite"}));
}

class IniForms : public testing::TempDirTest {
 protected:
  IniForms() : TempDirTest("bispec_ini_forms") {}
};

TEST_F(IniForms, SwitchesInIniFiles) {
  const std::string ini = path("a.ini");
  std::ofstream(ini) << "interlace = no\nquiet = yes\nminus-fnl = false\n";
  const SuiteParams s = parse_suite_args({"--config", ini});
  EXPECT_FALSE(s.interlace);
  EXPECT_TRUE(s.quiet);
  EXPECT_FALSE(s.minus_fnl);
  std::ofstream(ini) << "interlace = no\nquiet = yes\n";
  const MeasureParams m = parse_measure_args({"--config", ini, "--interlace"});
  EXPECT_TRUE(m.interlace);  // the flag overrides the file
  EXPECT_TRUE(m.quiet);
}

}  // namespace
}  // namespace bispec
