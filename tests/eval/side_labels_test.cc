// Tests of the side-label reader and the left-right flip rate.
#include "cmaps/eval/side_labels.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>

namespace cmaps {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::filesystem::path WriteTemp(const std::string& name, const std::string& contents) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

TEST(SideLabelsTest, ReadsMinusOneAndOne) {
  absl::StatusOr<std::vector<int>> labels =
      ReadSideLabels(WriteTemp("ok.labels", "-1\n1\n1\n-1\n"), 4);
  ASSERT_TRUE(labels.ok()) << labels.status();
  EXPECT_THAT(*labels, ElementsAre(-1, 1, 1, -1));
}

TEST(SideLabelsTest, RejectsOtherValuesAndWrongCounts) {
  const std::filesystem::path zero = WriteTemp("zero.labels", "-1\n0\n");
  absl::StatusOr<std::vector<int>> labels = ReadSideLabels(zero, 2);
  ASSERT_FALSE(labels.ok());
  EXPECT_THAT(labels.status().message(), HasSubstr(zero.string() + ":2:"));
  EXPECT_FALSE(ReadSideLabels(WriteTemp("two.labels", "2\n1\n"), 2).ok());
  EXPECT_FALSE(ReadSideLabels(WriteTemp("short.labels", "1\n1\n"), 3).ok());
  EXPECT_FALSE(ReadSideLabels(WriteTemp("long.labels", "1\n1\n1\n"), 2).ok());
  EXPECT_FALSE(ReadSideLabels(WriteTemp("text.labels", "left\n"), 1).ok());
}

TEST(SideFlipRateTest, CountsImagesOnTheWrongSide) {
  // Target: 6 vertices, sides L L L R R R. Template: 4 points.
  const std::vector<int> labels = {-1, -1, -1, 1, 1, 1};
  ShapeGroundTruth source, target;
  source.template_to_vertex = {0, 1, 2, 3};
  target.template_to_vertex = {0, 1, 4, 5};
  // Source vertex 0 -> 2 (same side as truth 0: ok), 1 -> 3 (truth 1 is L: flip),
  // 2 -> unmapped (skipped), 3 -> 0 (truth 5 is R: flip).
  const std::vector<int> map = {2, 3, -1, 0};
  absl::StatusOr<SideFlipSummary> summary = SideFlipRate(map, source, target, labels);
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->num_compared, 3);
  EXPECT_EQ(summary->num_flipped, 2);
  EXPECT_DOUBLE_EQ(summary->flip_rate, 2.0 / 3.0);
  EXPECT_THAT(summary->BriefReport(), HasSubstr("2 / 3"));
}

TEST(SideFlipRateTest, RejectsOutOfRangeIds) {
  const std::vector<int> labels = {-1, 1};
  ShapeGroundTruth source, target;
  source.template_to_vertex = {0};
  target.template_to_vertex = {1};
  const std::vector<int> bad_image = {2};
  EXPECT_FALSE(SideFlipRate(bad_image, source, target, labels).ok());
  target.template_to_vertex = {2};
  const std::vector<int> map = {0};
  EXPECT_FALSE(SideFlipRate(map, source, target, labels).ok());
  target.template_to_vertex = {0, 1};
  EXPECT_FALSE(SideFlipRate(map, source, target, labels).ok());
}

TEST(SideLabelsTest, ReadsFaust10Labels) {
  const std::filesystem::path path = std::filesystem::path(CMAPS_SHARED_DATA_DIR) /
                                     "faust10" / "faust_registrations.sym.labels";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no benchmark data at " << path;
  absl::StatusOr<std::vector<int>> labels = ReadSideLabels(path, 6890);
  ASSERT_TRUE(labels.ok()) << labels.status();
  // Counted with `sort | uniq -c`: 3519 on side -1, 3371 on side 1.
  EXPECT_EQ(std::count(labels->begin(), labels->end(), -1), 3519);
  EXPECT_EQ(std::count(labels->begin(), labels->end(), 1), 3371);

  // The identity map has no flips; a map sending everything to one vertex of side 1
  // flips exactly the points of side -1.
  const ShapeGroundTruth truth = IdentityGroundTruth(6890);
  std::vector<int> identity(6890);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(SideFlipRate(identity, truth, truth, *labels)->num_flipped, 0);
  const int right_vertex =
      static_cast<int>(std::find(labels->begin(), labels->end(), 1) - labels->begin());
  const std::vector<int> collapse(6890, right_vertex);
  EXPECT_EQ(SideFlipRate(collapse, truth, truth, *labels)->num_flipped, 3519);
}

}  // namespace
}  // namespace cmaps
