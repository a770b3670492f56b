// ExtendFromAnchors on exact copies of a point cloud (the true map is the only one
// that repeats every distance), and its refusals.
#include "cmaps/sync/anchor_extension.h"

#include "gtest/gtest.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

TEST(AnchorExtensionTest, TenExactAnchorsGiveTheWholeTrueMap) {
  const test::Collection c = test::MakeCollection(2, 60, 0.0, 3);
  PointMap anchors(60, kUnmapped);
  for (int s = 0; s < 60; s += 6) anchors[s] = c.TrueImage(0, s, 1);
  absl::StatusOr<PointMap> out =
      ExtendFromAnchors(anchors, {}, c.shapes[0], c.shapes[1], AnchorExtensionOptions());
  ASSERT_TRUE(out.ok()) << out.status();
  for (int s = 0; s < 60; ++s)
    EXPECT_EQ((*out)[s], c.TrueImage(0, s, 1)) << "sample " << s;
}

// Slightly noisy copies: the extension is right almost everywhere, and a wrong anchor
// keeps its own image (its neighbours' errors are the local kind Sec. 3 corrects).
TEST(AnchorExtensionTest, NoisyCopiesAndAWrongAnchor) {
  const test::Collection c = test::MakeCollection(2, 80, 0.003, 4);
  PointMap anchors(80, kUnmapped);
  for (int s = 0; s < 80; s += 4) anchors[s] = c.TrueImage(0, s, 1);
  anchors[8] = c.TrueImage(0, 9, 1);
  std::vector<double> confidence(80, 1.0);
  absl::StatusOr<PointMap> out =
      ExtendFromAnchors(anchors, confidence, c.shapes[0], c.shapes[1], {});
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ((*out)[8], c.TrueImage(0, 9, 1));
  int right = 0;
  for (int s = 0; s < 80; ++s) right += (*out)[s] == c.TrueImage(0, s, 1);
  EXPECT_GE(right, 72);  // 90%
}

TEST(AnchorExtensionTest, Refusals) {
  const test::Collection c = test::MakeCollection(2, 10, 0.0, 5);
  PointMap anchors(10, kUnmapped);
  EXPECT_FALSE(ExtendFromAnchors(anchors, {}, c.shapes[0], c.shapes[1], {}).ok());
  anchors[2] = 10;
  EXPECT_FALSE(ExtendFromAnchors(anchors, {}, c.shapes[0], c.shapes[1], {}).ok());
  anchors[2] = 3;
  EXPECT_FALSE(ExtendFromAnchors(anchors, std::vector<double>(9, 1.0), c.shapes[0],
                                 c.shapes[1], {})
                   .ok());
  AnchorExtensionOptions options;
  options.anchors = 0;
  EXPECT_FALSE(ExtendFromAnchors(anchors, {}, c.shapes[0], c.shapes[1], options).ok());
  EXPECT_TRUE(ExtendFromAnchors(anchors, {}, c.shapes[0], c.shapes[1], {}).ok());
}

}  // namespace
}  // namespace cmaps
