// Tests of turning --shapes arguments into mesh files.
#include "cmaps/pipeline/shape_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path MakeDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Touch(const fs::path& path) { std::ofstream(path) << "x"; }

TEST(ShapeFilesTest, FolderGivesItsMeshesSortedAndFilesAreKept) {
  const fs::path dir = MakeDir("shape_files_folder");
  Touch(dir / "b.OFF");
  Touch(dir / "a.ply");
  Touch(dir / "notes.txt");
  const fs::path other = MakeDir("shape_files_other") / "c.stl";
  Touch(other);
  const absl::StatusOr<std::vector<fs::path>> files =
      ExpandShapePaths(std::vector<std::string>{dir.string(), other.string()});
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->size(), 3);
  EXPECT_EQ((*files)[0].filename(), "a.ply");
  EXPECT_EQ((*files)[1].filename(), "b.OFF");
  EXPECT_EQ((*files)[2], other);
}

// Entries named like meshes that are no regular file are kept for the loader to refuse
// (or, with skip_invalid, to list as skipped), never dropped silently.
TEST(ShapeFilesTest, FolderKeepsEntriesThatAreNoRegularFile) {
  const fs::path dir = MakeDir("shape_files_special");
  Touch(dir / "a.off");
  fs::create_symlink("missing.off", dir / "dangling.off");
  ASSERT_EQ(::mkfifo((dir / "pipe.ply").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir / "zero.stl");
  fs::create_directories(dir / "folder.obj");
  fs::create_directories(dir / "plain_folder");
  const absl::StatusOr<std::vector<fs::path>> files =
      ExpandShapePaths(std::vector<std::string>{dir.string()});
  ASSERT_TRUE(files.ok()) << files.status();
  std::vector<std::string> names;
  for (const fs::path& file : *files) names.push_back(file.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"a.off", "dangling.off", "folder.obj",
                                             "pipe.ply", "zero.stl"}));
  fs::remove_all(dir);
}

TEST(ShapeFilesTest, Errors) {
  const fs::path empty = MakeDir("shape_files_empty");
  EXPECT_THAT(
      ExpandShapePaths(std::vector<std::string>{empty.string()}).status().message(),
      HasSubstr("holds no"));
  EXPECT_EQ(
      ExpandShapePaths(std::vector<std::string>{"/nonexistent/a.off"}).status().code(),
      absl::StatusCode::kNotFound);
  const fs::path one = MakeDir("shape_files_dup1") / "same.off";
  const fs::path two = MakeDir("shape_files_dup2") / "same.ply";
  Touch(one);
  Touch(two);
  EXPECT_THAT(ExpandShapePaths(std::vector<std::string>{one.string(), two.string()})
                  .status()
                  .message(),
              HasSubstr("same name"));
}

}  // namespace
}  // namespace cmaps
