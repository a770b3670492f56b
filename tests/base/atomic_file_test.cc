// Atomic file writes: the file appears whole or not at all, and no temporary file is
// left behind either way.
#include "cmaps/base/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace
}  // namespace cmaps
