// Crash consistency of cmaps' outputs: `cmaps build` and `cmaps export` are killed with
// SIGKILL at many moments (random ones over the whole run, and moments while their
// temporary file is being written), and after each kill the output path must hold
// either the previous complete file or the complete new one, byte for byte, never a
// part of either; a rerun after the kills must succeed. CMAPS_CRASH_KILLS=N (default 12)
// sets the random kills per command; 8 more land while the file is written.
//
// Not checked yet: that the next run removes the FILE.tmp-<pid> of killed runs (issue 15;
// base/atomic_file does not do it today). The test prints how many are left.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/tiny_collection.h"

extern char** environ;

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Starts `cmaps args...` with its output discarded; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings = {CMAPS_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_strings) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Exit status, or -signal when killed.
int Wait(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int RunCmaps(const std::vector<std::string>& args) { return Wait(Spawn(args)); }

bool HasTemporaryOf(const fs::path& path, pid_t pid) {
  return fs::exists(path.string() + ".tmp-" + std::to_string(pid));
}

// The temporary files writers left beside `path` (FILE.tmp-<pid>).
int StrayTemporaries(const fs::path& path) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    if (entry.path().filename().string().rfind(path.filename().string() + ".tmp-", 0) ==
        0)
      ++count;
  }
  return count;
}

struct KillReport {
  int kills = 0;         // runs killed before they finished
  int during_write = 0;  // of which while their temporary file existed
  int old_file = 0;      // outcomes: the path held the previous file
  int new_file = 0;      //           the complete new one
};

// Runs `args` (which write `out`) `random_kills` times killed at a random moment in
// [0, 1.2 x the duration of a full run], and `write_kills` times killed 0-2 ms after
// its temporary file appears; after each, `out` must be `old_bytes` or `new_bytes`.
KillReport KillRepeatedly(const std::vector<std::string>& args, const fs::path& out,
                          const std::string& old_bytes, const std::string& new_bytes,
                          double full_run_seconds, int random_kills, int write_kills,
                          uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * full_run_seconds);
  std::uniform_int_distribution<int> after_temp_us(0, 2000);
  KillReport report;
  for (int k = 0; k < random_kills + write_kills; ++k) {
    {
      std::ofstream reset(out, std::ios::binary | std::ios::trunc);
      reset << old_bytes;
    }
    const pid_t pid = Spawn(args);
    bool saw_temporary = false;
    if (k < random_kills) {
      std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
      saw_temporary = HasTemporaryOf(out, pid);
    } else {
      // Poll for the temporary file (bounded: 3 full runs), then kill soon after.
      const auto deadline =
          Clock::now() + std::chrono::duration<double>(3 * full_run_seconds + 1);
      while (!(saw_temporary = HasTemporaryOf(out, pid)) && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
      std::this_thread::sleep_for(std::chrono::microseconds(after_temp_us(rng)));
    }
    ::kill(pid, SIGKILL);
    const int status = Wait(pid);
    if (status == -SIGKILL) {
      ++report.kills;
      if (saw_temporary) ++report.during_write;
    } else {
      EXPECT_EQ(status, 0) << "kill " << k << ": the run failed on its own";
    }
    const std::string bytes = ReadBytes(out);
    if (bytes == old_bytes) {
      ++report.old_file;
    } else if (bytes == new_bytes) {
      ++report.new_file;
    } else {
      ADD_FAILURE() << "kill " << k << " left " << bytes.size() << " bytes at " << out
                    << ", neither the old file (" << old_bytes.size()
                    << ") nor the new one (" << new_bytes.size() << ")";
    }
  }
  return report;
}

int RandomKills() {
  const char* value = std::getenv("CMAPS_CRASH_KILLS");
  return value != nullptr ? std::max(1, std::atoi(value)) : 12;
}

class CrashConsistencyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("crash_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_ / "shapes");
    testing_client::MakeTinyCollection(*root_ / "shapes", *root_ / "maps.csv");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::vector<std::string> BuildArgs(int samples, const fs::path& out) {
    return {"build",          "--quiet",
            "--samples",      std::to_string(samples),
            "--shapes",       (*root_ / "shapes").string(),
            "--initial-maps", (*root_ / "maps.csv").string(),
            "--out",          out.string()};
  }
  // A complete run into `out`: its bytes and duration.
  static std::pair<std::string, double> CompleteRun(const std::vector<std::string>& args,
                                                    const fs::path& out) {
    const auto start = Clock::now();
    EXPECT_EQ(RunCmaps(args), 0);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return {ReadBytes(out), seconds};
  }
  static fs::path* root_;
};

fs::path* CrashConsistencyTest::root_ = nullptr;

TEST_F(CrashConsistencyTest, KilledBuildsLeaveTheOldSnapshotOrTheNewOne) {
  const fs::path out = *root_ / "built.cmaps";
  const auto [old_bytes, old_seconds] = CompleteRun(BuildArgs(24, out), out);
  const auto [new_bytes, seconds] = CompleteRun(BuildArgs(32, out), out);
  ASSERT_FALSE(old_bytes.empty());
  ASSERT_NE(old_bytes, new_bytes);
  // The build is deterministic, so "the new one" means these very bytes.
  ASSERT_EQ(CompleteRun(BuildArgs(32, out), out).first, new_bytes);

  const KillReport report = KillRepeatedly(BuildArgs(32, out), out, old_bytes, new_bytes,
                                           seconds, RandomKills(), 8, 1);
  std::printf("build (%.2f s): %d killed, %d while writing; old %d, new %d\n", seconds,
              report.kills, report.during_write, report.old_file, report.new_file);
  EXPECT_GE(report.during_write, 4) << "too few kills landed while the file was written";
  EXPECT_GE(report.old_file, 1);

  std::printf("stray temporaries after the kills: %d\n", StrayTemporaries(out));
  EXPECT_EQ(RunCmaps(BuildArgs(32, out)), 0);
  EXPECT_EQ(ReadBytes(out), new_bytes);
}

TEST_F(CrashConsistencyTest, KilledExportsLeaveTheOldCsvOrTheNewOne) {
  const fs::path snapshot = *root_ / "export_source.cmaps";
  ASSERT_EQ(RunCmaps(BuildArgs(32, snapshot)), 0);
  const fs::path out = *root_ / "maps_out.csv";
  const std::vector<std::string> args = {"export",    "--network", snapshot.string(),
                                         "--level",   "vertices",  "--out",
                                         out.string()};
  const std::vector<std::string> old_args = {"export",    "--network", snapshot.string(),
                                             "--level",   "samples",   "--out",
                                             out.string()};
  const auto [old_bytes, old_seconds] = CompleteRun(old_args, out);
  const auto [new_bytes, seconds] = CompleteRun(args, out);
  ASSERT_FALSE(old_bytes.empty());
  ASSERT_NE(old_bytes, new_bytes);
  ASSERT_EQ(CompleteRun(args, out).first, new_bytes);

  const KillReport report =
      KillRepeatedly(args, out, old_bytes, new_bytes, seconds, RandomKills(), 8, 2);
  std::printf("export (%.2f s): %d killed, %d while writing; old %d, new %d\n", seconds,
              report.kills, report.during_write, report.old_file, report.new_file);
  EXPECT_GE(report.during_write, 4) << "too few kills landed while the file was written";
  EXPECT_GE(report.old_file, 1);

  std::printf("stray temporaries after the kills: %d\n", StrayTemporaries(out));
  EXPECT_EQ(RunCmaps(args), 0);
  EXPECT_EQ(ReadBytes(out), new_bytes);
}

}  // namespace
}  // namespace cmaps
