// The staged build of `cmaps build --work-dir` (pipeline/build_stages.h) run the way a
// Kubernetes Indexed Job runs it: every shard of every stage a separate process (the
// shard index from JOB_COMPLETION_INDEX where --shards is used), in an order a cluster
// could choose; the snapshot must be the one-process build's, byte for byte. Also:
// resuming after a partial run and after kill -9, damaged records, a work directory
// of another build, and stages run out of order.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "client/tiny_collection.h"
#include "testing/command_runner.h"
#include "testing/sanitizers.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test::CommandResult;

// `env` ("NAME=value ...") is set for the command (e.g. "JOB_COMPLETION_INDEX=1"). The
// 300 s bound is stretched under a sanitizer (testing/sanitizers.h): under ASan, on the
// loaded machine, a resumed build outlasted it (exit 124).
CommandResult RunCmaps(const std::string& args, const std::string& env = "") {
  return test::RunCommand(
      (env.empty() ? "" : "env " + env + " ") + CMAPS_BINARY + " " + args,
      300 * test::kSanitizerSlowdown);
}

class BuildStagesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("build_stages_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    testing_client::MakeTinyCollection(shapes(), csv());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path shapes() { return *root_ / "shapes"; }
  static fs::path csv() { return *root_ / "maps.csv"; }
  static fs::path Path(const std::string& name) { return *root_ / name; }
  // The input flags every stage is given; `matcher`: without --initial-maps.
  static std::string Inputs(bool matcher) {
    std::string flags = "--quiet --samples 48 --shapes " + shapes().string();
    if (!matcher) flags += " --initial-maps " + csv().string();
    return flags;
  }
  // The one-process build's snapshot (built once per kind).
  static const std::string& Reference(bool matcher) {
    std::string& bytes = matcher ? *matcher_reference_ : *csv_reference_;
    if (bytes.empty()) {
      const fs::path out =
          Path(matcher ? "reference_matcher.cmaps" : "reference_csv.cmaps");
      const CommandResult built =
          RunCmaps("build " + Inputs(matcher) + " --out " + out.string());
      EXPECT_EQ(built.exit_status, 0) << built.output;
      bytes = test::ReadFileBytes(out);
    }
    return bytes;
  }
  static CommandResult Stage(bool matcher, const fs::path& dir, const std::string& rest,
                             const std::string& env = "") {
    return RunCmaps(
        "build " + Inputs(matcher) + " --work-dir " + dir.string() + " " + rest, env);
  }

  static inline fs::path* root_ = nullptr;
  static inline std::string* matcher_reference_ = new std::string;
  static inline std::string* csv_reference_ = new std::string;
};

TEST_F(BuildStagesTest, ListStagesPrintsTheContract) {
  const CommandResult listed = RunCmaps("build --list-stages");
  ASSERT_EQ(listed.exit_status, 0) << listed.output;
  EXPECT_EQ(listed.output,
            "preprocess shardable\nspectra shardable\ninitial_maps shardable\n"
            "maps whole\nassemble whole\n");
}

// Each shard a separate process, shards of one stage in reverse order, different shard
// counts per stage, as an Indexed Job per stage would run them.
TEST_F(BuildStagesTest, ShardedProcessesGiveTheOneProcessSnapshot) {
  const fs::path dir = Path("sharded");
  for (const std::string index : {"1", "0"}) {
    const CommandResult r = Stage(true, dir, "--stage preprocess --shards 2",
                                  "JOB_COMPLETION_INDEX=" + index);
    ASSERT_EQ(r.exit_status, 0) << r.output;
  }
  for (const std::string shard : {"2/3", "0/3", "1/3"}) {
    const CommandResult r = Stage(true, dir, "--stage spectra --shard " + shard);
    ASSERT_EQ(r.exit_status, 0) << r.output;
  }
  for (const std::string index : {"0", "3", "1", "2"}) {
    const CommandResult r = Stage(true, dir, "--stage initial_maps --shards 4",
                                  "JOB_COMPLETION_INDEX=" + index);
    ASSERT_EQ(r.exit_status, 0) << r.output;
    // 6 shapes: all 30 ordered pairs; the last shard completes the stage.
    EXPECT_THAT(r.output, HasSubstr(index == "2" ? "of 30 unit(s) in this shard"
                                                 : "of 30 unit(s)"));
    EXPECT_THAT(r.output,
                HasSubstr(index == "2" ? "stage complete" : "not complete yet"));
  }
  const CommandResult maps = Stage(true, dir, "--stage maps");
  ASSERT_EQ(maps.exit_status, 0) << maps.output;
  const fs::path out = Path("sharded.cmaps");
  const CommandResult assembled =
      Stage(true, dir, "--stage assemble --out " + out.string());
  ASSERT_EQ(assembled.exit_status, 0) << assembled.output;
  EXPECT_THAT(assembled.output, HasSubstr("wrote " + out.string()));
  const std::string reference = Reference(true);
  ASSERT_FALSE(reference.empty());
  EXPECT_TRUE(test::ReadFileBytes(out) == reference) << "sharded snapshot differs";
}

TEST_F(BuildStagesTest, LaterStageRefusesWhileAShardOfAnEarlierOneIsMissing) {
  const fs::path dir = Path("incomplete");
  ASSERT_EQ(Stage(false, dir, "--stage preprocess --shard 0/2").exit_status, 0);
  const CommandResult early = Stage(false, dir, "--stage spectra");
  EXPECT_EQ(early.exit_status, 1);
  EXPECT_THAT(early.output, HasSubstr("stage preprocess is not complete"));
  EXPECT_THAT(early.output, HasSubstr("figure_03.off"));  // shard 1/2: inputs 3-5
}

// A partial run (one shard of the first stage), then the whole build: the finished
// units are not recomputed, and the snapshot is the one-process build's.
TEST_F(BuildStagesTest, ResumedBuildGivesTheSameSnapshot) {
  const fs::path dir = Path("resumed");
  ASSERT_EQ(Stage(false, dir, "--stage preprocess --shard 0/2").exit_status, 0);
  const fs::path out = Path("resumed.cmaps");
  const CommandResult resumed = Stage(false, dir, "--out " + out.string());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("preprocess: 6 of 6 unit(s) in this shard, "
                                        "3 computed, 3 resumed"));
  EXPECT_TRUE(test::ReadFileBytes(out) == Reference(false));

  // Run again: every stage is complete and skipped; assemble writes the same file.
  const CommandResult again = Stage(false, dir, "--out " + out.string());
  ASSERT_EQ(again.exit_status, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("preprocess: complete, skipped"));
  EXPECT_THAT(again.output, HasSubstr("maps: complete, skipped"));
  EXPECT_TRUE(test::ReadFileBytes(out) == Reference(false));
}

TEST_F(BuildStagesTest, DamagedRecordIsComputedAgain) {
  const fs::path dir = Path("damaged");
  const fs::path out = Path("damaged.cmaps");
  ASSERT_EQ(Stage(false, dir, "--out " + out.string()).exit_status, 0);
  const fs::path record = dir / "preprocess" / "000002.shape.cmaps";
  ASSERT_TRUE(fs::exists(record));
  fs::resize_file(record, fs::file_size(record) / 2);
  fs::remove(dir / "preprocess" / "000002.cmaps");
  const CommandResult repaired = Stage(false, dir, "--out " + out.string());
  ASSERT_EQ(repaired.exit_status, 0) << repaired.output;
  EXPECT_THAT(repaired.output, HasSubstr("preprocess: 6 of 6 unit(s) in this shard, "
                                         "1 computed, 5 resumed"));
  EXPECT_TRUE(test::ReadFileBytes(out) == Reference(false));
}

// kill -9 in the middle of the build (once the first stage is complete), then resume.
TEST_F(BuildStagesTest, BuildKilledWithSigkillResumes) {
  const fs::path dir = Path("killed");
  const fs::path out = Path("killed.cmaps");
  const std::string command = std::string("exec ") + CMAPS_BINARY + " build " +
                              Inputs(true) + " --work-dir " + dir.string() + " --out " +
                              out.string() + " >/dev/null 2>&1";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Bounded wait (2 minutes) for the first stage to complete, then kill.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (!fs::exists(dir / "preprocess.done") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(fs::exists(dir / "preprocess.done"));
  EXPECT_FALSE(fs::exists(out)) << "the build finished before it was killed";
  const CommandResult resumed = Stage(true, dir, "--out " + out.string());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("preprocess: complete, skipped"));
  EXPECT_TRUE(test::ReadFileBytes(out) == Reference(true));
}

TEST_F(BuildStagesTest, WorkDirOfAnotherBuildIsRefused) {
  const fs::path dir = Path("other");
  ASSERT_EQ(Stage(false, dir, "--stage preprocess").exit_status, 0);
  const CommandResult other = RunCmaps(
      "build --quiet --samples 40 --shapes " + shapes().string() + " --initial-maps " +
      csv().string() + " --work-dir " + dir.string() + " --stage preprocess");
  EXPECT_EQ(other.exit_status, 1);
  EXPECT_THAT(other.output, HasSubstr("holds another build"));
  EXPECT_THAT(other.output, HasSubstr("'samples 48' there, 'samples 40' now"));
}

TEST_F(BuildStagesTest, UsageErrors) {
  const fs::path dir = Path("usage");
  EXPECT_EQ(Stage(false, dir, "--stage nope").exit_status, 2);
  EXPECT_EQ(Stage(false, dir, "--stage preprocess --shard 2/2").exit_status, 2);
  EXPECT_EQ(Stage(false, dir, "--stage preprocess --shard 0/2 --shards 2").exit_status,
            2);
  const CommandResult no_index =
      Stage(false, dir, "--stage preprocess --shards 2", "env -u JOB_COMPLETION_INDEX");
  EXPECT_EQ(no_index.exit_status, 2);
  EXPECT_THAT(no_index.output, HasSubstr("JOB_COMPLETION_INDEX"));
  EXPECT_EQ(Stage(false, dir, "--stage assemble").exit_status, 2);  // needs --out
  EXPECT_EQ(
      RunCmaps("build --shapes " + shapes().string() + " --stage preprocess").exit_status,
      2);  // needs --work-dir
}

}  // namespace
}  // namespace cmaps
