// Atomic file writes: the file appears whole or not at all, and no temporary file is
// left behind either way.
#include "cmaps/base/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace cmaps {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// One folder per test process (ctest runs tests concurrently).
fs::path TestDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) /
                       ("atomic_file_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFileTest, WriteReplacesTheFileWholeAndLeavesNoTemporary) {
  const fs::path dir = TestDir("write");
  const fs::path path = dir / "out.bin";
  std::ofstream(path) << "old contents";
  const std::string bytes("new\0contents", 12);
  ASSERT_TRUE(WriteFileAtomically(path, bytes).ok());
  EXPECT_EQ(ReadFile(path), bytes);
  EXPECT_FALSE(fs::exists(TemporaryPathFor(path)));
  fs::remove_all(dir);
}

TEST(AtomicFileTest, WriteIntoAMissingFolderFailsAndCreatesNothing) {
  const fs::path dir = TestDir("missing");
  const fs::path path = dir / "no_such_folder" / "out.bin";
  const absl::Status status = WriteFileAtomically(path, "bytes");
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no_such_folder"), std::string::npos) << status;
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(AtomicFileTest, StreamedTemporaryIsCommittedOntoThePath) {
  const fs::path dir = TestDir("commit");
  const fs::path path = dir / "maps.csv";
  std::ofstream(path) << "old";
  const fs::path temporary = TemporaryPathFor(path);
  EXPECT_EQ(temporary.parent_path(), path.parent_path());
  EXPECT_NE(temporary, path);
  {
    std::ofstream out(temporary);
    for (int i = 0; i < 1000; ++i) out << i << ",row\n";
  }
  const std::string written = ReadFile(temporary);
  ASSERT_TRUE(CommitTemporaryFile(temporary, path).ok());
  EXPECT_EQ(ReadFile(path), written);
  EXPECT_FALSE(fs::exists(temporary));
  fs::remove_all(dir);
}

TEST(AtomicFileTest, CommitFailureRemovesTheTemporaryAndKeepsThePath) {
  const fs::path dir = TestDir("failure");
  // A missing temporary: nothing to commit, the old file stays.
  const fs::path path = dir / "kept.csv";
  std::ofstream(path) << "old";
  EXPECT_FALSE(CommitTemporaryFile(dir / "absent.tmp", path).ok());
  EXPECT_EQ(ReadFile(path), "old");
  // A rename onto an existing folder fails: the temporary is removed.
  const fs::path folder = dir / "a_folder";
  fs::create_directories(folder / "inside");
  const fs::path temporary = TemporaryPathFor(folder);
  std::ofstream(temporary) << "bytes";
  EXPECT_FALSE(CommitTemporaryFile(temporary, folder).ok());
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_TRUE(fs::is_directory(folder / "inside"));
  fs::remove_all(dir);
}

TEST(AtomicFileTest, SymbolicLinkIsFollowedAndItsTargetReplacedAtomically) {
  const fs::path dir = TestDir("link");
  fs::create_directories(dir / "real");
  const fs::path target = dir / "real" / "net.cmaps";
  std::ofstream(target) << "old";
  const fs::path link = dir / "latest.cmaps";
  fs::create_symlink("real/net.cmaps", link);
  const fs::path chain = dir / "chain.cmaps";
  fs::create_symlink("latest.cmaps", chain);
  ASSERT_TRUE(WriteFileAtomically(chain, "new").ok());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_symlink(chain));
  EXPECT_EQ(ReadFile(target), "new");
  // The temporary was made next to the target, so the rename did not cross folders.
  EXPECT_EQ(TemporaryPathFor(chain).parent_path(), dir / "real");
  // A dangling link: its target is created.
  const fs::path dangling = dir / "dangling.cmaps";
  fs::create_symlink("real/created.cmaps", dangling);
  ASSERT_TRUE(WriteFileAtomically(dangling, "made").ok());
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_EQ(ReadFile(dir / "real" / "created.cmaps"), "made");
  // A loop of links is refused, naming the path.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  const absl::Status loop = WriteFileAtomically(dir / "loop_a", "x");
  EXPECT_FALSE(loop.ok());
  EXPECT_NE(loop.message().find("loop_a"), std::string::npos) << loop;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  fs::remove_all(dir);
}

TEST(AtomicFileTest, FifoAndFolderAreNeverReplaced) {
  const fs::path dir = TestDir("special");
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const absl::Status status = WriteFileAtomically(fifo, "bytes");
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition) << status;
  EXPECT_EQ(fs::symlink_status(fifo).type(), fs::file_type::fifo);
  // Through a link too.
  fs::create_symlink("pipe.csv", dir / "link.csv");
  EXPECT_FALSE(WriteFileAtomically(dir / "link.csv", "bytes").ok());
  EXPECT_EQ(fs::symlink_status(fifo).type(), fs::file_type::fifo);
  EXPECT_FALSE(fs::exists(TemporaryPathFor(fifo)));
  fs::remove_all(dir);
}

// The pid of a process that has ended (and been reaped).
pid_t DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(AtomicFileTest, NextWriteRemovesStaleTemporariesOfDeadProcessesOnly) {
  const fs::path dir = TestDir("stale");
  const fs::path path = dir / "net.cmaps";
  const fs::path dead = dir / ("net.cmaps.tmp-" + std::to_string(DeadPid()));
  const fs::path alive = dir / ("net.cmaps.tmp-" + std::to_string(::getppid()));
  const fs::path other_file = dir / ("other.cmaps.tmp-" + std::to_string(DeadPid()));
  const fs::path not_a_pid = dir / "net.cmaps.tmp-12ab";
  for (const fs::path& file : {dead, alive, other_file, not_a_pid}) {
    std::ofstream(file) << "left over";
  }
  ASSERT_TRUE(WriteFileAtomically(path, "new").ok());
  EXPECT_EQ(ReadFile(path), "new");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive)) << "a running process's temporary is kept";
  EXPECT_TRUE(fs::exists(other_file)) << "another path's temporary is not ours to remove";
  EXPECT_TRUE(fs::exists(not_a_pid));
  fs::remove_all(dir);
}

// A child that starts a streamed write, says so on a pipe, and waits to be signalled.
void SignalDuringStreamedWrite(int signal_number) {
  const fs::path dir = TestDir("signal_" + std::to_string(signal_number));
  const fs::path path = dir / "export.csv";
  std::ofstream(path) << "old";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    RemoveTemporaryFilesOnSignal();
    const fs::path temporary = TemporaryPathFor(path);
    { std::ofstream(temporary) << "half of the rows"; }
    const char byte = 1;
    (void)!::write(ready[1], &byte, 1);
    for (int i = 0; i < 100; ++i) ::usleep(100'000);  // at most 10 s
    ::_exit(3);
  }
  ::close(ready[1]);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  const fs::path temporary = dir / ("export.csv.tmp-" + std::to_string(child));
  EXPECT_TRUE(fs::exists(temporary));
  ASSERT_EQ(::kill(child, signal_number), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  // The signal still ends the process, as it would without the handler.
  EXPECT_TRUE(WIFSIGNALED(status));
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), signal_number);
  }
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_EQ(ReadFile(path), "old");
  fs::remove_all(dir);
}

TEST(AtomicFileTest, SigintRemovesTheTemporaryFile) { SignalDuringStreamedWrite(SIGINT); }

TEST(AtomicFileTest, SigtermRemovesTheTemporaryFile) {
  SignalDuringStreamedWrite(SIGTERM);
}

// Threads writing different files at once share the registry of temporaries (one slot
// each, reused as soon as a write ends): every file lands whole, no temporary is left,
// and under ThreadSanitizer (docs/SANITIZERS.md) the slots' paths are never read while
// another thread fills them.
TEST(AtomicFileTest, ThreadsWritingDifferentFilesAtOnceAllLand) {
  const fs::path dir = TestDir("threads");
  constexpr int kThreads = 4;
  constexpr int kWrites = 200;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&dir, t] {
      for (int k = 0; k < kWrites; ++k) {
        const fs::path path = dir / ("file" + std::to_string(t));
        const std::string text = std::to_string(t) + ":" + std::to_string(k);
        EXPECT_TRUE(WriteFileAtomically(path, text).ok());
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(ReadFile(dir / ("file" + std::to_string(t))),
              std::to_string(t) + ":" + std::to_string(kWrites - 1));
  }
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << entry.path();
    ++files;
  }
  EXPECT_EQ(files, kThreads);
}

}  // namespace
}  // namespace cmaps
