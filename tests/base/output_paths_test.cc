// Output paths are checked before any work: folders, devices, FIFOs, inputs and other
// outputs are refused, a link is judged by the file it points to.
#include "cmaps/base/output_paths.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "testing/mesh_files.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

absl::Status Check(const std::vector<NamedPath>& outputs,
                   const std::vector<NamedPath>& inputs = {}) {
  return CheckOutputPaths(outputs, inputs);
}

void ExpectNoTemporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(OutputPathsTest, NewFileAndExistingRegularFileAreAccepted) {
  const fs::path dir = test::TestDir();
  std::ofstream(dir / "old.cmaps") << "old";
  EXPECT_TRUE(
      Check({{"--out", dir / "new.cmaps"}, {"--summary", dir / "old.cmaps"}}).ok());
  EXPECT_FALSE(fs::exists(dir / "new.cmaps")) << "checking creates no output";
  ExpectNoTemporaries(dir);
  fs::remove_all(dir);
}

// A temporary left by an earlier process that had this process's pid is garbage, not a
// reason to refuse the output.
TEST(OutputPathsTest, LeftoverTemporaryWithOurPidDoesNotBlockTheCheck) {
  const fs::path dir = test::TestDir();
  std::ofstream(dir / ("o.cmaps.tmp-" + std::to_string(::getpid()))) << "left over";
  EXPECT_TRUE(Check({{"--out", dir / "o.cmaps"}}).ok());
  ExpectNoTemporaries(dir);
  fs::remove_all(dir);
}

TEST(OutputPathsTest, MissingFolderIsReportedBeforeAnyWork) {
  const fs::path dir = test::TestDir();
  const absl::Status status = Check({{"--summary", dir / "no_such" / "s.json"}});
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound) << status;
  EXPECT_THAT(status.message(), HasSubstr("--summary"));
  EXPECT_THAT(status.message(), HasSubstr("no_such"));
  fs::remove_all(dir);
}

TEST(OutputPathsTest, FolderDeviceAndFifoAreRefused) {
  const fs::path dir = test::TestDir();
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_directories(dir / "d.cmaps");
  const struct {
    fs::path path;
    const char* kind;
  } cases[] = {{dir / "d.cmaps", "a folder"},
               {"/dev/null", "a character device"},
               {fifo, "a FIFO"}};
  for (const auto& c : cases) {
    const absl::Status status = Check({{"--out", c.path}});
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.path;
    EXPECT_THAT(status.message(), HasSubstr(c.kind));
    EXPECT_THAT(status.message(), HasSubstr(c.path.string()));
  }
  // A link to a device is judged by the device.
  fs::create_symlink("/dev/null", dir / "null.cmaps");
  EXPECT_THAT(Check({{"--out", dir / "null.cmaps"}}).message(),
              HasSubstr("a character device"));
  EXPECT_THAT(Check({{"--out", dir / ""}}).message(), HasSubstr("names no file"));
  fs::remove_all(dir);
}

TEST(OutputPathsTest, UnwritableFolderIsRefused) {
  if (::geteuid() == 0) {
    // Root may write anywhere; a read-only mount is what refuses root.
    if (fs::exists("/proc/version")) {
      const absl::Status status = Check({{"--out", "/proc/out.cmaps"}});
      EXPECT_FALSE(status.ok());
      EXPECT_THAT(status.message(), HasSubstr("/proc/out.cmaps"));
    }
    return;
  }
  const fs::path dir = test::TestDir();
  fs::create_directories(dir / "locked");
  fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  const absl::Status status = Check({{"--out", dir / "locked" / "o.cmaps"}});
  EXPECT_EQ(status.code(), absl::StatusCode::kPermissionDenied) << status;
  fs::permissions(dir / "locked", fs::perms::owner_all);
  fs::remove_all(dir);
}

TEST(OutputPathsTest, AnInputIsNeverAnOutputWhateverItsName) {
  const fs::path dir = test::TestDir();
  const fs::path mesh = dir / "a.off";
  std::ofstream(mesh) << "OFF";
  fs::create_directories(dir / "sub");
  fs::create_symlink("../a.off", dir / "sub" / "link.off");
  fs::create_hard_link(mesh, dir / "hard.off");
  const std::vector<NamedPath> inputs = {{"--initial-maps", dir / "maps.csv"},
                                         {"--shapes", mesh}};
  for (const fs::path& out :
       {mesh, dir / "sub" / ".." / "a.off", dir / "sub" / "link.off", dir / "hard.off"}) {
    const absl::Status status = Check({{"--out", out}}, inputs);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << out;
    EXPECT_THAT(status.message(), HasSubstr("same file as the input"));
    EXPECT_THAT(status.message(), HasSubstr("(--shapes)"));
  }
  EXPECT_EQ(fs::file_size(mesh), 3u);
  fs::remove_all(dir);
}

TEST(OutputPathsTest, TwoOutputsMustDiffer) {
  const fs::path dir = test::TestDir();
  const absl::Status same =
      Check({{"--out", dir / "o.json"}, {"--summary", dir / "o.json"}});
  EXPECT_EQ(same.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(same.message(), HasSubstr("--summary"));
  EXPECT_THAT(same.message(), HasSubstr("--out"));
  // The same file under two names, before it exists: compared by folder and name.
  fs::create_directories(dir / "sub");
  EXPECT_FALSE(
      Check({{"--out", dir / "o.json"}, {"--summary", dir / "sub" / ".." / "o.json"}})
          .ok());
  fs::create_symlink("o.json", dir / "alias.json");
  EXPECT_FALSE(
      Check({{"--out", dir / "o.json"}, {"--summary", dir / "alias.json"}}).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cmaps
