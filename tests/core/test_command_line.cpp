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

TEST(CommandLine, HelpListsEveryOption) {
  const std::string help = format_options_help(kSpecs);
  EXPECT_NE(help.find("--out DIR"), std::string::npos);
  EXPECT_NE(help.find("--quiet"), std::string::npos);
}

}  // namespace
}  // namespace gnep::core
