// Tests of the one I/O-error helper: codes by cause, messages that start with the name.
#include "cmaps/base/file_error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cmaps {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(FileErrorTest, CodeByCause) {
  EXPECT_EQ(FileError("open", "a", ENOENT).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(FileError("open", "a", ENOTDIR).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(FileError("open", "a", EACCES).code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(FileError("write", "a", EROFS).code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(FileError("read", "a", EIO).code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(FileError("write", "a", ENOSPC).code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(
      FileError("open", "a", std::make_error_code(std::errc::no_such_file_or_directory))
          .code(),
      absl::StatusCode::kNotFound);
}

TEST(FileErrorTest, MessageStartsWithTheName) {
  const absl::Status status = FileError("open", "dir/x.off", ENOENT);
  EXPECT_THAT(std::string(status.message()), StartsWith("dir/x.off: cannot open: "));
  EXPECT_THAT(std::string(status.message()), HasSubstr("No such file"));
}

TEST(FileErrorTest, OpenErrorAfterAFailedStream) {
  const std::filesystem::path missing =
      std::filesystem::path(::testing::TempDir()) / "file_error_test_missing" / "x.csv";
  std::ifstream in(missing);
  ASSERT_FALSE(in);
  const absl::Status status = OpenError(missing);
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound) << status;
  EXPECT_THAT(std::string(status.message()), StartsWith(missing.string() + ": "));
  // Without errno the helper looks at the path itself.
  errno = 0;
  EXPECT_EQ(OpenError(missing, "x.csv").code(), absl::StatusCode::kNotFound);
  errno = 0;
  EXPECT_EQ(OpenError(::testing::TempDir(), "tmp").code(),
            absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace cmaps
