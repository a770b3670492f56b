// Input files: only regular files are opened, and a FIFO, a device or a folder is
// refused at once, naming the file and what it is.
#include "cmaps/base/input_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "testing/fifo.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

absl::Status OpenStatus(const fs::path& path) {
  return InputFile::Open(path, "the input").status();
}

TEST(InputFileTest, ReadsARegularFileWholeOrAsAStream) {
  const fs::path path = test::TestDir() / "in.txt";
  std::ofstream(path) << "line one\nline two\n";
  absl::StatusOr<InputFile> file = InputFile::Open(path);
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->size(), 18u);
  EXPECT_EQ(file->name(), path.string());
  std::unique_ptr<std::istream> in = file->Stream();
  std::string line;
  ASSERT_TRUE(std::getline(*in, line));
  EXPECT_EQ(line, "line one");
  ASSERT_TRUE(std::getline(*in, line));
  EXPECT_EQ(line, "line two");
  EXPECT_FALSE(std::getline(*in, line));
  absl::StatusOr<std::string> bytes = ReadInputFile(path, "in.txt", 100);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(*bytes, "line one\nline two\n");
}

TEST(InputFileTest, ReadAllRefusesAFileOverTheLimitBeforeReading) {
  const fs::path path = test::TestDir() / "big.txt";
  std::ofstream(path) << std::string(101, 'x');
  const absl::StatusOr<std::string> bytes = ReadInputFile(path, "big.txt", 100);
  EXPECT_EQ(bytes.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(bytes.status().message(), HasSubstr("big.txt: 101 bytes"));
}

TEST(InputFileTest, AFifoIsRefusedAtOnce) {
  const absl::Status status = test::ReadFromFifo(test::TestDir() / "fifo", OpenStatus);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_EQ(status.message(), "the input: not a regular file (a FIFO)");
}

TEST(InputFileTest, DevicesAndFoldersAreRefused) {
  const absl::Status device = OpenStatus("/dev/zero");
  EXPECT_EQ(device.code(), absl::StatusCode::kInvalidArgument) << device;
  EXPECT_EQ(device.message(), "the input: not a regular file (a character device)");
  const absl::Status folder = OpenStatus(test::TestDir());
  EXPECT_EQ(folder.message(), "the input: not a regular file (a folder)");
}

TEST(InputFileTest, AMissingFileIsNotFound) {
  const absl::Status status = OpenStatus(test::TestDir() / "nope");
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound) << status;
  EXPECT_THAT(status.message(), HasSubstr("the input: cannot open"));
}

}  // namespace
}  // namespace cmaps
