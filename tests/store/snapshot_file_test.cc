// Tests of the snapshot container: round trip, and a clear error (never a crash) for
// every truncation, every flipped byte, a wrong magic and an unknown version; files of
// format 1 (what main wrote before format 2) still load; lying headers and huge files are
// refused from the header and table alone, before any payload is allocated.
#include "cmaps/store/snapshot_file.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "cmaps/store/byte_io.h"
#include "testing/fifo.h"
#include "testing/largest_allocation.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::LargestAllocationDuring;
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

// Format 1 as main's SnapshotFile::Serialize wrote it (before format 2): header,
// then per section its tag, u64 size, u32 CRC and payload, then the trailer CRC.
std::string SerializeFormat1(
    const std::vector<std::pair<std::string, std::string>>& sections) {
  ByteWriter out;
  out.PutArray("CMAPSNAP", 8);
  out.Put<uint32_t>(1);
  out.Put<uint32_t>(static_cast<uint32_t>(sections.size()));
  for (const auto& [tag, payload] : sections) {
    out.PutArray(tag.data(), 4);
    out.Put<uint64_t>(payload.size());
    out.Put<uint32_t>(Crc32(payload));
    out.PutArray(payload.data(), payload.size());
  }
  std::string bytes = out.Release();
  const uint32_t trailer = Crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&trailer), 4);
  return bytes;
}

// A format-2 header and table (with a valid header CRC) claiming `sections`, no payloads.
std::string Format2Header(const std::vector<std::pair<std::string, uint64_t>>& sections,
                          uint32_t byte_order_mark = 0x01020304) {
  ByteWriter out;
  out.PutArray("CMAPSNAP", 8);
  out.Put<uint32_t>(2);
  out.Put<uint32_t>(byte_order_mark);
  out.Put<uint32_t>(static_cast<uint32_t>(sections.size()));
  for (const auto& [tag, size] : sections) {
    out.PutArray(tag.data(), 4);
    out.Put<uint32_t>(1);
    out.Put<uint64_t>(size);
    out.Put<uint32_t>(0);
  }
  out.Put<uint32_t>(Crc32(out.bytes()));
  return out.Release();
}

// Closes a crafted file with a valid trailer.
std::string WithTrailer(std::string bytes) {
  const uint32_t trailer = Crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&trailer), 4);
  return bytes;
}

std::filesystem::path WriteFile(const std::string& name, const std::string& bytes) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

TEST(SnapshotFileTest, Format1FilesStillLoadWithSectionVersion1) {
  const std::string old = SerializeFormat1(
      {{"SHAP", "shape bytes"}, {"NETW", std::string(100, '\x7f')}, {"EMPT", ""}});
  const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(old);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->sections(), Example().sections());
  EXPECT_EQ(parsed->SectionVersion("NETW"), 1U);
  const absl::StatusOr<SnapshotFile> read =
      SnapshotFile::Read(WriteFile("snapshot_format1.cmaps", old));
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->sections(), Example().sections());
  for (size_t n = 0; n < old.size(); ++n) {
    EXPECT_FALSE(SnapshotFile::Parse(std::string_view(old).substr(0, n)).ok()) << n;
  }
}

TEST(SnapshotFileTest, WritesFormat2WithTheByteOrderMark) {
  const std::string bytes = Example().Serialize();
  uint32_t version, mark;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&mark, bytes.data() + 12, 4);
  EXPECT_EQ(version, 2U);
  EXPECT_EQ(mark, 0x01020304U);
  EXPECT_EQ(static_cast<uint8_t>(bytes[12]), 0x04);  // little endian on disk
}

TEST(SnapshotFileTest, SectionVersionsRoundTripAndNewerOnesAreRefused) {
  SnapshotFile file;
  file.SetSection("SHPS", "a", 1);
  file.SetSection("NETW", "b", 7);
  const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(file.Serialize());
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->SectionVersion("SHPS"), 1U);
  EXPECT_EQ(parsed->SectionVersion("NETW"), 7U);
  EXPECT_EQ(parsed->SectionVersion("NONE"), 0U);
  const absl::StatusOr<const std::string*> supported =
      parsed->SupportedSection("NETW", 7);
  ASSERT_TRUE(supported.ok());
  EXPECT_EQ(**supported, "b");
  const absl::StatusOr<const std::string*> newer = parsed->SupportedSection("NETW", 6);
  EXPECT_EQ(newer.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(newer.status().message(), HasSubstr("NETW has version 7"));
  const absl::StatusOr<const std::string*> absent = parsed->SupportedSection("NONE", 1);
  ASSERT_TRUE(absent.ok());
  EXPECT_EQ(*absent, nullptr);
}

TEST(SnapshotFileTest, DuplicateTagsAreRefusedInBothFormats) {
  const absl::StatusOr<SnapshotFile> old = SnapshotFile::Parse(
      SerializeFormat1({{"SHPS", "a"}, {"NETW", "b"}, {"SHPS", "c"}}));
  EXPECT_EQ(old.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(old.status().message(), HasSubstr("SHPS appears twice"));
  // Format 2 with valid header, section and trailer checksums.
  ByteWriter out;
  out.PutArray("CMAPSNAP", 8);
  out.Put<uint32_t>(2);
  out.Put<uint32_t>(0x01020304);
  out.Put<uint32_t>(2);
  for (const char* payload : {"a", "c"}) {
    out.PutArray("SHPS", 4);
    out.Put<uint32_t>(1);
    out.Put<uint64_t>(1);
    out.Put<uint32_t>(Crc32(payload));
  }
  out.Put<uint32_t>(Crc32(out.bytes()));
  out.PutArray("ac", 2);
  const absl::StatusOr<SnapshotFile> crafted =
      SnapshotFile::Parse(WithTrailer(out.Release()));
  EXPECT_EQ(crafted.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(crafted.status().message(), HasSubstr("SHPS appears twice"));
}

TEST(SnapshotFileTest, AnotherByteOrderIsNamed) {
  const absl::StatusOr<SnapshotFile> swapped =
      SnapshotFile::Parse(WithTrailer(Format2Header({}, 0x04030201)));
  EXPECT_EQ(swapped.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(swapped.status().message(), HasSubstr("byte order"));
}

TEST(SnapshotFileTest, ShortFilesWithTheMagicSayTruncated) {
  const std::string bytes = Example().Serialize();
  for (size_t n = 1; n <= 24; ++n) {
    const absl::StatusOr<SnapshotFile> parsed =
        SnapshotFile::Parse(std::string_view(bytes).substr(0, n));
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kDataLoss) << n;
    EXPECT_THAT(parsed.status().message(), HasSubstr("truncated")) << n;
  }
  EXPECT_THAT(SnapshotFile::Parse("CMAPSNAX").status().message(), HasSubstr("bad magic"));
  EXPECT_THAT(SnapshotFile::Parse("").status().message(), HasSubstr("empty"));
}

TEST(SnapshotFileTest, SizesThatDoNotTileTheFileAreRefused) {
  // Claims 10 bytes of payload where 3 are present, then where 30 are present.
  const std::string header = Format2Header({{"SHPS", 10}});
  const absl::StatusOr<SnapshotFile> short_body =
      SnapshotFile::Parse(WithTrailer(header + "abc"));
  EXPECT_EQ(short_body.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(short_body.status().message(), HasSubstr("claims 10 bytes"));
  const absl::StatusOr<SnapshotFile> long_body =
      SnapshotFile::Parse(WithTrailer(header + std::string(30, 'x')));
  EXPECT_EQ(long_body.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(long_body.status().message(), HasSubstr("sections end at byte"));
}

TEST(SnapshotFileTest, ALyingHeaderIsRefusedBeforeAnyPayloadIsAllocated) {
  // Each claim is refused from the header and table alone: a section of 2^62 bytes, a
  // table of 2^32 - 1 sections, sizes that would sum past 2^64 and wrap.
  const std::vector<std::string> lies = {
      WithTrailer(Format2Header({{"SHPS", uint64_t{1} << 62}}) + std::string(64, 'x')),
      WithTrailer(Format2Header({}).substr(0, 16) + std::string("\xff\xff\xff\xff", 4) +
                  std::string(64, 'x')),
      WithTrailer(Format2Header({{"SHPS", 8}, {"NETW", ~uint64_t{0} - 7}}) +
                  std::string(16, 'x')),
  };
  for (size_t i = 0; i < lies.size(); ++i) {
    absl::Status status;
    const size_t largest =
        LargestAllocationDuring([&] { status = SnapshotFile::Parse(lies[i]).status(); });
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << i << ": " << status;
    EXPECT_LT(largest, size_t{4096}) << i;
  }
}

// A 6 GiB file that uses no disk: ftruncate leaves a hole after what was written.
std::filesystem::path SparseFile(const std::string& name, const std::string& head,
                                 uint64_t size) {
  const std::filesystem::path path = WriteFile(name, head);
  const int fd = ::open(path.c_str(), O_WRONLY);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(::ftruncate(fd, static_cast<off_t>(size)), 0);
  ::close(fd);
  return path;
}

TEST(SnapshotFileTest, AHugeSparseFileIsRefusedFromItsHeaderWithBoundedMemory) {
  constexpr uint64_t kSixGiB = uint64_t{6} << 30;
  const std::filesystem::path zeros =
      SparseFile("snapshot_sparse_zeros.cmaps", "", kSixGiB);
  // The right magic and a table claiming 1 GiB of sections in a 6 GiB file.
  const std::filesystem::path lying =
      SparseFile("snapshot_sparse_lying.cmaps",
                 Format2Header({{"SHPS", uint64_t{1} << 30}}), kSixGiB);
  for (const std::filesystem::path& path : {zeros, lying}) {
    absl::Status status;
    const size_t largest =
        LargestAllocationDuring([&] { status = SnapshotFile::Read(path).status(); });
    EXPECT_FALSE(status.ok()) << path;
    EXPECT_THAT(status.message(), HasSubstr(path.string()));
    EXPECT_LT(largest, size_t{4096}) << path << ": " << status;
    std::filesystem::remove(path);
  }
}

TEST(SnapshotFileTest, ReadRefusesWhatIsNotARegularFile) {
  EXPECT_EQ(SnapshotFile::Read(testing::TempDir()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// A FIFO given as the snapshot must be refused before open() waits for a writer.
TEST(SnapshotFileTest, AFifoIsRefusedWithoutBlocking) {
  const absl::Status status = test::ReadFromFifo(
      test::TestDir() / "fifo.cmaps",
      [](const auto& path) { return SnapshotFile::Read(path).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps
