// Tests of the CLI flag parser.
#include "command_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cmaps::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::vector<FlagSpec> kSpecs = {
    {"shapes", true, true}, {"out", true}, {"samples", true}, {"quiet", false}};

TEST(ParseFlagsTest, MultiValuedSingleValuedAndSwitches) {
  const absl::StatusOr<ParsedFlags> flags = ParseFlags(
      {"--shapes", "a.off", "b.off", "--out=x.cmaps", "--quiet", "--samples", "64"},
      kSpecs);
  ASSERT_TRUE(flags.ok()) << flags.status();
  EXPECT_THAT(flags->GetAll("shapes"), ElementsAre("a.off", "b.off"));
  EXPECT_EQ(flags->Get("out"), "x.cmaps");
  EXPECT_TRUE(flags->Has("quiet"));
  EXPECT_EQ(*flags->GetInt("samples", 512, 2, 1000), 64);
  EXPECT_EQ(*flags->GetInt("absent", 512, 2, 1000), 512);
}

TEST(ParseFlagsTest, Errors) {
  EXPECT_THAT(ParseFlags({"--bogus"}, kSpecs).status().message(),
              HasSubstr("unknown flag"));
  EXPECT_THAT(ParseFlags({"--out"}, kSpecs).status().message(),
              HasSubstr("needs a value"));
  EXPECT_THAT(ParseFlags({"--out", "a", "b"}, kSpecs).status().message(),
              HasSubstr("unexpected argument 'b'"));
  EXPECT_THAT(ParseFlags({"--out", "a", "--out", "b"}, kSpecs).status().message(),
              HasSubstr("given twice"));
  EXPECT_THAT(ParseFlags({"--quiet=1"}, kSpecs).status().message(),
              HasSubstr("no value"));
  const absl::StatusOr<ParsedFlags> flags = ParseFlags({"--samples", "1e9"}, kSpecs);
  ASSERT_TRUE(flags.ok());
  EXPECT_FALSE(flags->GetInt("samples", 512, 2, 1000).ok());
}

}  // namespace
}  // namespace cmaps::cli
