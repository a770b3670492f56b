// Tests of turning --shapes arguments into mesh files.
#include "cmaps/pipeline/shape_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
