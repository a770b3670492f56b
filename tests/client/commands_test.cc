// Tests of the command table: every command's help names every flag it accepts, and
// the shared prologue (--help, unknown and required flags) behaves the same for all.
#include "commands.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"

namespace cmaps::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(CommandsTest, NamesAreUniqueAndFound) {
  std::set<absl::string_view> names;
  for (const Command& command : Commands()) {
    EXPECT_TRUE(names.insert(command.name).second) << command.name;
    EXPECT_EQ(FindCommand(command.name), &command);
    EXPECT_NE(command.run, nullptr) << command.name;
  }
  EXPECT_EQ(names.size(), 6);
  EXPECT_EQ(FindCommand("frobnicate"), nullptr);
  EXPECT_EQ(FindCommand("help"), nullptr);  // main.cc answers it, from Usage()
}

TEST(CommandsTest, HelpNamesEveryFlagTheCommandAccepts) {
  for (const Command& command : Commands()) {
    ::testing::internal::CaptureStdout();
    const int status = RunCommand(command, {"--help"});
    const std::string help = ::testing::internal::GetCapturedStdout();
    EXPECT_EQ(status, kExitOk) << command.name;
    EXPECT_EQ(help, command.help);
    EXPECT_THAT(help, StartsWith(absl::StrCat("usage: cmaps ", command.name, " ")));
    for (const FlagSpec& flag : command.flags) {
      EXPECT_THAT(help, HasSubstr("--" + flag.name)) << command.name;
    }
    for (const auto& group : command.required) {
      for (const std::string& flag : group) {
        EXPECT_TRUE(std::any_of(command.flags.begin(), command.flags.end(),
                                [&](const FlagSpec& spec) { return spec.name == flag; }))
            << command.name << " requires an undeclared flag --" << flag;
      }
    }
  }
}

TEST(CommandsTest, UsageListsEveryCommandWithItsSummary) {
  const std::string usage = Usage();
  EXPECT_THAT(usage, StartsWith("usage: cmaps <command> [flags]"));
  for (const Command& command : Commands()) {
    EXPECT_THAT(usage, HasSubstr(absl::StrCat("  ", command.name, " ")));
    EXPECT_THAT(usage, HasSubstr(command.summary));
  }
  EXPECT_THAT(usage, HasSubstr("  help "));
}

TEST(CommandsTest, UnknownAndMissingFlagsAreUsageErrors) {
  for (const Command& command : Commands()) {
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(RunCommand(command, {"--bogus"}), kExitUsage) << command.name;
    const std::string error = ::testing::internal::GetCapturedStderr();
    EXPECT_THAT(
        error, HasSubstr(absl::StrCat("cmaps ", command.name, ": unknown flag --bogus")));
    EXPECT_THAT(error, HasSubstr(command.help));  // the help follows the message
  }
  const Command& lookup = *FindCommand("lookup");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunCommand(lookup, {"--network", "n", "--source", "a", "--target", "b"}),
            kExitUsage);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("one of --vertex, --sample is required"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunCommand(*FindCommand("build"), {"--shapes", "x"}), kExitUsage);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("--out is required"));
}

TEST(CommandsTest, BuildHelpDescribesTheBuiltInMatcher) {
  const absl::string_view help = FindCommand("build")->help;
  EXPECT_THAT(std::string(help), HasSubstr("built-in matcher"));
  EXPECT_THAT(std::string(help), ::testing::Not(HasSubstr("not landed")));
}

}  // namespace
}  // namespace cmaps::cli
