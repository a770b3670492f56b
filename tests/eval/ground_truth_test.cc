// Tests of the .vts reader / writer and the template ground truth of benchmark folders.
#include "cmaps/eval/ground_truth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "testing/fifo.h"

namespace cmaps {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

class GroundTruthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("cmaps_gt_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "corres");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path Write(const std::string& name, const std::string& contents) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << contents;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(GroundTruthTest, ReadsOneBasedIdsAsZeroBased) {
  absl::StatusOr<std::vector<int>> ids = ReadVts(Write("a.vts", "3\n1\n2\n"), 3);
  ASSERT_TRUE(ids.ok()) << ids.status();
  EXPECT_THAT(*ids, ElementsAre(2, 0, 1));
}

TEST_F(GroundTruthTest, AcceptsCrlfBlanksAroundValuesAndTrailingBlankLines) {
  absl::StatusOr<std::vector<int>> ids =
      ReadVts(Write("a.vts", "  5\r\n\t1 \r\n4\n\n  \n"), 5);
  ASSERT_TRUE(ids.ok()) << ids.status();
  EXPECT_THAT(*ids, ElementsAre(4, 0, 3));
  // No final newline is fine too.
  ids = ReadVts(Write("b.vts", "1\n2"), 2);
  ASSERT_TRUE(ids.ok()) << ids.status();
  EXPECT_THAT(*ids, ElementsAre(0, 1));
}

struct BadVtsCase {
  std::string contents;
  std::string expected_line;  // "<file>:<line>:"
  std::string expected_words;
};

TEST_F(GroundTruthTest, RejectsBadEntriesNamingFileAndLine) {
  const std::vector<BadVtsCase> cases = {
      {"1\n0\n3\n", ":2:", "outside [1, 4]"},
      {"1\n2\n-3\n", ":3:", "outside [1, 4]"},
      {"5\n", ":1:", "outside [1, 4]"},
      {"1\nabc\n", ":2:", "expected one integer"},
      {"1\n2\n1.5\n", ":3:", "expected one integer"},
      {"1 2\n", ":1:", "expected one integer"},
      {"1\n\n2\n", ":2:", "blank line between entries"},
      {"99999999999999999999\n", ":1:", "expected one integer"},
  };
  for (const BadVtsCase& c : cases) {
    const std::filesystem::path path = Write("bad.vts", c.contents);
    absl::StatusOr<std::vector<int>> ids = ReadVts(path, 4);
    ASSERT_FALSE(ids.ok()) << "accepted: " << c.contents;
    EXPECT_EQ(ids.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(ids.status().message(), HasSubstr(path.string() + c.expected_line))
        << c.contents;
    EXPECT_THAT(ids.status().message(), HasSubstr(c.expected_words)) << c.contents;
  }
}

TEST_F(GroundTruthTest, RejectsEmptyMissingAndBadVertexCount) {
  EXPECT_EQ(ReadVts(Write("empty.vts", ""), 4).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadVts(Write("blank.vts", "\n \n"), 4).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadVts(dir_ / "missing.vts", 4).status().code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(ReadVts(Write("a.vts", "1\n"), 0).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(GroundTruthTest, RefusesHugeFilesBeforeReadingThem) {
  // A sparse file just over the 64 MiB limit: refused from its size alone.
  const std::filesystem::path path = Write("huge.vts", "1\n");
  std::filesystem::resize_file(path, (std::uintmax_t{64} << 20) + 1);
  EXPECT_EQ(ReadVts(path, 4).status().code(), absl::StatusCode::kResourceExhausted);
}

TEST_F(GroundTruthTest, WriteVtsRoundTripsAndIsOneBased) {
  const std::vector<int> ids = {0, 41, 7, 7};
  ASSERT_TRUE(WriteVts(ids, dir_ / "w.vts").ok());
  std::ifstream in(dir_ / "w.vts");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "1\n42\n8\n8\n");
  absl::StatusOr<std::vector<int>> back = ReadVts(dir_ / "w.vts", 42);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, ids);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "w.vts.tmp"));
  const std::vector<int> negative = {3, -1};
  EXPECT_EQ(WriteVts(negative, dir_ / "n.vts").code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(GroundTruthTest, ReadsTemplateGroundTruthWithAndWithoutMirror) {
  Write("corres/plain.vts", "2\n3\n");
  absl::StatusOr<ShapeGroundTruth> plain = ReadTemplateGroundTruth(dir_, "plain", 3);
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_THAT(plain->template_to_vertex, ElementsAre(1, 2));
  EXPECT_FALSE(plain->template_to_vertex_mirrored.has_value());
  EXPECT_EQ(plain->num_template_points(), 2);

  Write("corres/both.vts", "2\n3\n");
  Write("corres/both.sym.vts", "3\n1\n");
  absl::StatusOr<ShapeGroundTruth> both = ReadTemplateGroundTruth(dir_, "both", 3);
  ASSERT_TRUE(both.ok()) << both.status();
  ASSERT_TRUE(both->template_to_vertex_mirrored.has_value());
  EXPECT_THAT(*both->template_to_vertex_mirrored, ElementsAre(2, 0));

  Write("corres/short.vts", "2\n3\n");
  Write("corres/short.sym.vts", "3\n");
  EXPECT_EQ(ReadTemplateGroundTruth(dir_, "short", 3).status().code(),
            absl::StatusCode::kInvalidArgument);
  Write("corres/badsym.vts", "2\n3\n");
  Write("corres/badsym.sym.vts", "3\n4\n");
  EXPECT_EQ(ReadTemplateGroundTruth(dir_, "badsym", 3).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadTemplateGroundTruth(dir_, "nothing", 3).status().code(),
            absl::StatusCode::kNotFound);
}

TEST(IdentityGroundTruthTest, IsTheVertexList) {
  const ShapeGroundTruth truth = IdentityGroundTruth(4);
  EXPECT_THAT(truth.template_to_vertex, ElementsAre(0, 1, 2, 3));
  EXPECT_FALSE(truth.template_to_vertex_mirrored.has_value());
  EXPECT_TRUE(IdentityGroundTruth(0).template_to_vertex.empty());
}

// The vertex count from an OFF header ("OFF\n<V> <F> <E>"), read independently of
// cmaps' mesh reader.
int OffVertexCount(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string magic;
  int num_vertices = -1;
  in >> magic >> num_vertices;
  return magic == "OFF" ? num_vertices : -1;
}

TEST(FaustGroundTruthTest, ReadsFaust5kTemplateFiles) {
  const std::filesystem::path dir =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  if (!std::filesystem::exists(dir / "corres" / "tr_reg_000.vts")) {
    GTEST_SKIP() << "no benchmark data at " << dir;
  }
  const int num_vertices = OffVertexCount(dir / "tr_reg_000.off");
  ASSERT_GT(num_vertices, 4000);
  absl::StatusOr<ShapeGroundTruth> truth =
      ReadTemplateGroundTruth(dir, "tr_reg_000", num_vertices);
  ASSERT_TRUE(truth.ok()) << truth.status();
  ASSERT_EQ(truth->template_to_vertex.size(), 5000u);
  ASSERT_TRUE(truth->template_to_vertex_mirrored.has_value());
  ASSERT_EQ(truth->template_to_vertex_mirrored->size(), 5000u);
  // First line of the file is 4415 (1-based).
  EXPECT_EQ(truth->template_to_vertex[0], 4414);
  int differing = 0;
  for (int k = 0; k < 5000; ++k) {
    EXPECT_GE(truth->template_to_vertex[k], 0);
    EXPECT_LT(truth->template_to_vertex[k], num_vertices);
    differing += truth->template_to_vertex[k] != (*truth->template_to_vertex_mirrored)[k];
  }
  // Only points on the symmetry plane coincide with their mirror.
  EXPECT_GT(differing, 4000);
}

TEST_F(GroundTruthTest, AFifoIsRefusedWithoutBlocking) {
  const absl::Status status = test::ReadFromFifo(
      dir_ / "fifo.vts", [](const auto& path) { return ReadVts(path, 4).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps
