// Tests of the streaming snapshot writer: its file is byte for byte SnapshotFile's
// Serialize (no section, empty sections, versions, a payload larger than the buffer,
// appended in pieces of any size), it holds a bounded buffer whatever the file's size,
// and every failure (bad tags, an order other than the declared one, a missing section,
// a folder that is not there, a writer dropped before its commit) leaves no file and no
// temporary, and an existing file untouched.
#include "cmaps/store/snapshot_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "cmaps/store/snapshot_file.h"
#include "testing/command_runner.h"
#include "testing/largest_allocation.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;

std::string RandomBytes(size_t size, uint32_t seed) {
  std::mt19937 random(seed);
  std::string bytes(size, '\0');
  for (char& c : bytes) c = static_cast<char>(random() & 0xFF);
  return bytes;
}

// Writes `file`'s sections through a SnapshotWriter, each payload in pieces of at most
// `piece` bytes.
absl::Status WriteInPieces(const SnapshotFile& file, const std::filesystem::path& path,
                           size_t piece) {
  std::vector<SnapshotWriter::Section> order;
  for (const auto& [tag, payload] : file.sections()) {
    order.push_back({tag, file.SectionVersion(tag)});
  }
  absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, order);
  if (!out.ok()) return out.status();
  for (const auto& [tag, payload] : file.sections()) {
    if (absl::Status s = out->BeginSection(tag); !s.ok()) return s;
    for (size_t at = 0; at < payload.size(); at += piece) {
      if (absl::Status s = out->Append(std::string_view(payload).substr(at, piece));
          !s.ok()) {
        return s;
      }
    }
  }
  return out->Commit();
}

// The names in `dir`, to check that a failure leaves nothing (no *.tmp-*) behind.
std::vector<std::string> Names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

std::vector<SnapshotFile> Examples() {
  std::vector<SnapshotFile> files(5);
  // files[0]: no section at all.
  files[1].SetSection("EMPT", "");
  files[2].SetSection("SHAP", "shape bytes");
  files[2].SetSection("NETW", std::string(100, '\x7f'), 3);
  files[2].SetSection("EMPT", "");
  files[2].SetSection("ZZZZ", "");
  // Payloads around and over the writer's 1 MiB buffer.
  files[3].SetSection("DENS", RandomBytes((size_t{1} << 20) - 1, 1));
  files[3].SetSection("INIT", RandomBytes(size_t{1} << 20, 2));
  files[3].SetSection("NETW", RandomBytes((size_t{3} << 20) + 17, 3), 2);
  files[3].SetSection("SHPS", RandomBytes(5, 4));
  files[4].SetSection("AAAA", RandomBytes(4096, 5));
  files[4].SetSection("BBBB", "");
  return files;
}

TEST(Crc32CombineTest, IsTheCrcOfTheConcatenation) {
  const std::string bytes = RandomBytes(70000, 7);
  for (const size_t split : {size_t{0}, size_t{1}, size_t{3}, size_t{1000}, size_t{65536},
                             bytes.size() - 1, bytes.size()}) {
    const std::string_view a = std::string_view(bytes).substr(0, split);
    const std::string_view b = std::string_view(bytes).substr(split);
    EXPECT_EQ(Crc32Combine(Crc32(a), Crc32(b), b.size()), Crc32(bytes)) << split;
  }
  EXPECT_EQ(Crc32Combine(Crc32("12345"), Crc32("6789"), 4), 0xCBF43926U);
}

TEST(SnapshotWriterTest, WritesTheBytesOfSerialize) {
  const std::filesystem::path dir = test::TestDir();
  const std::vector<SnapshotFile> files = Examples();
  for (size_t f = 0; f < files.size(); ++f) {
    const std::string expected = files[f].Serialize();
    for (const size_t piece :
         {size_t{1} << 30, size_t{1} << 20, size_t{1000}, size_t{7}}) {
      if (piece < 1000 && expected.size() > 100000) continue;  // a byte at a time: slow
      const std::filesystem::path path = dir / "written.cmaps";
      ASSERT_TRUE(WriteInPieces(files[f], path, piece).ok()) << f;
      EXPECT_TRUE(test::ReadFileBytes(path) == expected)
          << f << " in pieces of " << piece;
      const absl::StatusOr<SnapshotFile> read = SnapshotFile::Read(path);
      ASSERT_TRUE(read.ok()) << read.status();
      EXPECT_EQ(read->sections(), files[f].sections());
    }
    // WriteAtomically goes through the writer.
    const std::filesystem::path path = dir / "atomic.cmaps";
    ASSERT_TRUE(files[f].WriteAtomically(path).ok());
    EXPECT_TRUE(test::ReadFileBytes(path) == expected) << f;
    EXPECT_THAT(Names(dir),
                ::testing::UnorderedElementsAre("written.cmaps", "atomic.cmaps"));
  }
}

TEST(SnapshotWriterTest, HoldsABoundedBufferWhateverTheFileSize) {
  const std::filesystem::path path = test::TestDir() / "large.cmaps";
  const std::string piece = RandomBytes(100000, 8);
  constexpr int kPieces = 160;  // 16 MB
  absl::Status status;
  const size_t largest = test::LargestAllocationDuring([&] {
    absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, {{"SHPS"}});
    status = out.status();
    if (!status.ok()) return;
    status = out->BeginSection("SHPS");
    for (int i = 0; i < kPieces && status.ok(); ++i) status = out->Append(piece);
    if (status.ok()) status = out->Commit();
  });
  ASSERT_TRUE(status.ok()) << status;
  EXPECT_LE(largest, size_t{2} << 20);
  const absl::StatusOr<SnapshotFile> read = SnapshotFile::Read(path);
  ASSERT_TRUE(read.ok()) << read.status();
  ASSERT_NE(read->FindSection("SHPS"), nullptr);
  EXPECT_EQ(read->FindSection("SHPS")->size(), piece.size() * kPieces);
}

TEST(SnapshotWriterTest, BadTagsAreRefusedBeforeAnyFileIsMade) {
  const std::filesystem::path dir = test::TestDir();
  const std::filesystem::path path = dir / "bad.cmaps";
  const std::vector<std::vector<SnapshotWriter::Section>> bad = {
      {{"NETW"}, {"INIT"}},  // not in increasing order
      {{"NETW"}, {"NETW"}},  // twice
      {{"NET"}},             // too short
      {{"SHAPES"}}};         // too long
  for (const auto& sections : bad) {
    const absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, sections);
    EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument) << out.status();
    EXPECT_THAT(Names(dir), ::testing::IsEmpty());
  }
}

TEST(SnapshotWriterTest, FailuresLeaveNoFileAndTheOldOneUntouched) {
  const std::filesystem::path dir = test::TestDir();
  const std::filesystem::path path = dir / "kept.cmaps";
  SnapshotFile old;
  old.SetSection("OLDS", "the previous snapshot");
  ASSERT_TRUE(old.WriteAtomically(path).ok());
  const std::string old_bytes = test::ReadFileBytes(path);

  {  // A section out of the declared order; every later call gives the same error.
    absl::StatusOr<SnapshotWriter> out =
        SnapshotWriter::Create(path, {{"INIT"}, {"NETW"}});
    ASSERT_TRUE(out.ok()) << out.status();
    const absl::Status status = out->BeginSection("NETW");
    EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(status.message(), HasSubstr("the next one is INIT"));
    EXPECT_THAT(Names(dir), ::testing::ElementsAre("kept.cmaps"));
    EXPECT_EQ(out->Append("x"), status);
    EXPECT_EQ(out->Commit(), status);
  }
  {  // Bytes before any section.
    absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, {{"INIT"}});
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_EQ(out->Append("x").code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_EQ(out->Commit().code(), absl::StatusCode::kFailedPrecondition);
  }
  {  // A declared section never written.
    absl::StatusOr<SnapshotWriter> out =
        SnapshotWriter::Create(path, {{"INIT"}, {"NETW"}});
    ASSERT_TRUE(out.ok()) << out.status();
    ASSERT_TRUE(out->BeginSection("INIT").ok());
    ASSERT_TRUE(out->Append(RandomBytes(3 << 20, 9)).ok());
    const absl::Status status = out->Commit();
    EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(status.message(), HasSubstr("NETW was not written"));
  }
  {  // Dropped before its commit, with bytes already in the temporary file.
    absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, {{"INIT"}});
    ASSERT_TRUE(out.ok()) << out.status();
    ASSERT_TRUE(out->BeginSection("INIT").ok());
    ASSERT_TRUE(out->Append(RandomBytes(3 << 20, 10)).ok());
    EXPECT_EQ(Names(dir).size(), 2U);  // the temporary file is there meanwhile
  }
  EXPECT_THAT(Names(dir), ::testing::ElementsAre("kept.cmaps"));
  EXPECT_TRUE(test::ReadFileBytes(path) == old_bytes);

  // A folder that does not exist: the file system's error, naming the file.
  const absl::StatusOr<SnapshotWriter> missing =
      SnapshotWriter::Create(dir / "no-such-folder" / "x.cmaps", {{"INIT"}});
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound) << missing.status();
  EXPECT_THAT(missing.status().message(), HasSubstr("no-such-folder"));
  EXPECT_THAT(Names(dir), ::testing::ElementsAre("kept.cmaps"));
}

TEST(SnapshotWriterTest, ACommittedWriterIsDone) {
  const std::filesystem::path path = test::TestDir() / "once.cmaps";
  absl::StatusOr<SnapshotWriter> out = SnapshotWriter::Create(path, {{"INIT"}});
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_TRUE(out->BeginSection("INIT").ok());
  ASSERT_TRUE(out->Append("payload").ok());
  ASSERT_TRUE(out->Commit().ok());
  EXPECT_EQ(out->Append("more").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(out->Commit().code(), absl::StatusCode::kFailedPrecondition);
  const absl::StatusOr<SnapshotFile> read = SnapshotFile::Read(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read->FindSection("INIT"), "payload");
}

}  // namespace
}  // namespace cmaps
