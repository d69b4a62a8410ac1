#include "gnep/core/command_line.h"

#include <gtest/gtest.h>

#include "gnep/core/input_error.h"

namespace gnep::core {
namespace {

const std::vector<OptionSpec> kSpecs = {{"--out", "DIR", "where"}, {"--quiet", "", "hush"}};

TEST(CommandLine, ParsesValuesAndFlags) {
  const ParsedOptions p = parse_options(kSpecs, {"--out", "x", "--quiet"}, "run");
  EXPECT_EQ(p.get("--out").value(), "x");
  EXPECT_TRUE(p.has("--quiet"));
  EXPECT_FALSE(p.get("--missing").has_value());
}

TEST(CommandLine, UnknownOptionIsAnInputError) {
  EXPECT_THROW(parse_options(kSpecs, {"--bogus"}, "run"), core::InputError);
}

TEST(CommandLine, MissingValueIsAnInputError) {
  EXPECT_THROW(parse_options(kSpecs, {"--out"}, "run"), core::InputError);
}

TEST(CommandLine, CountsAreRangeChecked) {
  EXPECT_EQ(parse_count("--seed", "42", 0, 100), 42u);
  EXPECT_THROW(parse_count("--seed", "-1", 0, 100), core::InputError);
  EXPECT_THROW(parse_count("--seed", "101", 0, 100), core::InputError);
  EXPECT_THROW(parse_count("--seed", "4x", 0, 100), core::InputError);
  EXPECT_THROW(parse_count("--seed", "99999999999999999999999", 0, 100), core::InputError);
}

TEST(CommandLine, UnknownOptionPointsAtTheProgramsHelp) {
  const auto message = [](const std::string& command, const std::string& program) {
    try {
      parse_options(kSpecs, {"--bogus"}, command, program);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("run", "gnep-cosim"), "command line: unknown option '--bogus' (see 'gnep-cosim run --help')");
  EXPECT_EQ(message("", "gnep-car-sim"), "command line: unknown option '--bogus' (see 'gnep-car-sim --help')");
}

TEST(CommandLine, RepeatedOptionsCanBeRefused) {
  const ParsedOptions twice = parse_options(kSpecs, {"--out", "a", "--out", "b"}, "run");
  EXPECT_EQ(twice.get("--out").value(), "b");  // the parser itself keeps lists
  EXPECT_THROW(reject_repeated_options(kSpecs, twice), InputError);
  EXPECT_NO_THROW(reject_repeated_options(kSpecs, parse_options(kSpecs, {"--out", "a", "--quiet"}, "run")));
}

TEST(CommandLine, RealsAreRangeCheckedAndFinite) {
  EXPECT_DOUBLE_EQ(parse_real("--rate", "50", 0.0, 100.0, true), 50.0);
  EXPECT_DOUBLE_EQ(parse_real("--rate", "100", 0.0, 100.0, true), 100.0);
  EXPECT_DOUBLE_EQ(parse_real("--deg", "-360", -360.0, 360.0), -360.0);
  for (const char* bad : {"0", "100.5", "fast", "", " 5", "5 ", "inf", "nan", "1e999"}) {
    EXPECT_THROW(parse_real("--rate", bad, 0.0, 100.0, true), InputError) << bad;
  }
  try {
    parse_real("--rate", "fast", 0.0, 100.0, true);
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "command line: field '--rate': expected a number in (0, 100], got 'fast'");
  }
}

TEST(CommandLine, HelpListsEveryOption) {
  const std::string help = format_options_help(kSpecs);
  EXPECT_NE(help.find("--out DIR"), std::string::npos);
  EXPECT_NE(help.find("--quiet"), std::string::npos);
}

}  // namespace
}  // namespace gnep::core
