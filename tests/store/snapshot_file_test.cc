// Tests of the snapshot container: round trip, and a clear error (never a crash) for
// every truncation, every flipped byte, a wrong magic and an unknown version.
#include "cmaps/store/snapshot_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

SnapshotFile Example() {
  SnapshotFile file;
  file.SetSection("SHAP", "shape bytes");
  file.SetSection("NETW", std::string(100, '\x7f'));
  file.SetSection("EMPT", "");
  return file;
}

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  // The CRC-32 check value of "123456789" (IEEE 802.3) is 0xCBF43926.
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(Crc32(""), 0U);
}

TEST(SnapshotFileTest, RoundTrip) {
  const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(Example().Serialize());
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->sections(), Example().sections());
  ASSERT_NE(parsed->FindSection("SHAP"), nullptr);
  EXPECT_EQ(*parsed->FindSection("SHAP"), "shape bytes");
  EXPECT_EQ(parsed->FindSection("NONE"), nullptr);
}

TEST(SnapshotFileTest, EveryTruncationIsRefused) {
  const std::string bytes = Example().Serialize();
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(SnapshotFile::Parse(std::string_view(bytes).substr(0, n)).ok()) << n;
  }
}

TEST(SnapshotFileTest, EveryFlippedByteIsRefused) {
  const std::string bytes = Example().Serialize();
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string corrupt = bytes;
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x10);
    EXPECT_FALSE(SnapshotFile::Parse(corrupt).ok()) << i;
  }
}

TEST(SnapshotFileTest, UnknownVersionIsNamed) {
  SnapshotFile file;
  std::string bytes = file.Serialize();
  bytes[8] = 99;  // version field, then fix the trailer so only the version is wrong
  const uint32_t crc = Crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(bytes);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.status().message(), HasSubstr("version 99"));
}

TEST(SnapshotFileTest, NotASnapshot) {
  EXPECT_THAT(SnapshotFile::Parse("OFF\n3 1 0\n").status().message(),
              HasSubstr("bad magic"));
}

TEST(SnapshotFileTest, WriteAtomicallyThenReadBack) {
  const std::filesystem::path dir = testing::TempDir();
  const std::filesystem::path path = dir / "snapshot_roundtrip.cmaps";
  ASSERT_TRUE(Example().WriteAtomically(path).ok());
  const absl::StatusOr<SnapshotFile> read = SnapshotFile::Read(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->sections(), Example().sections());
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp-")));
  }
}

TEST(SnapshotFileTest, ReadNamesTheFileAndEnforcesTheSizeLimit) {
  const std::filesystem::path path =
      std::filesystem::path(testing::TempDir()) / "snapshot_truncated.cmaps";
  {
    std::ofstream out(path, std::ios::binary);
    const std::string bytes = Example().Serialize();
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const absl::StatusOr<SnapshotFile> truncated = SnapshotFile::Read(path);
  ASSERT_FALSE(truncated.ok());
  EXPECT_THAT(truncated.status().message(), HasSubstr(path.string()));
  EXPECT_EQ(SnapshotFile::Read(path, 10).status().code(),
            absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(SnapshotFile::Read("/nonexistent/x.cmaps").status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace cmaps
