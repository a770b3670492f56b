// Tests of the model graph M_init and of point maps as 0/1 soft maps.
#include "cmaps/maps/model_graph.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cmaps/maps/point_map.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;

InitialMap Map(int source, int target, PointMap image, double weight = 1.0) {
  InitialMap map;
  map.source = source;
  map.target = target;
  map.weight = weight;
  map.map = std::move(image);
  return map;
}

TEST(PointMapTest, ToSoftMapIsTheZeroOneMatrix) {
  const PointMap map = {2, kUnmapped, 0, 2, 7};  // 7 is out of range: treated unmapped
  const SoftMap x = ToSoftMap(map, 3);
  ASSERT_EQ(x.rows(), 5);
  ASSERT_EQ(x.cols(), 3);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(x);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(5, 3);
  expected(0, 2) = 1;
  expected(2, 0) = 1;
  expected(3, 2) = 1;
  EXPECT_EQ(dense, expected);
  EXPECT_EQ(x.nonZeros(), 3);
}

TEST(ModelGraphTest, AddMapRejectsInvalidMaps) {
  const std::vector<int> samples = {3, 2, 4};
  ModelGraph graph(3);
  struct Case {
    InitialMap map;
    const char* message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {Map(-1, 1, {0, 0, 0}), "out of range"},
      {Map(0, 3, {0, 0, 0}), "out of range"},
      {Map(1, 1, {0, 0}), "itself"},
      {Map(0, 1, {0, 0, 0}, 0.0), "weight"},
      {Map(0, 1, {0, 0, 0}, -2.0), "weight"},
      {Map(0, 1, {0, 0, 0}, nan), "weight"},
      {Map(0, 1, {0, 0, 0}, inf), "weight"},
      {Map(0, 1, {0, 0}), "entries"},        // size 2, source has 3 samples
      {Map(0, 1, {0, 0, 0, 0}), "entries"},  // size 4
      {Map(0, 1, {0, 2, 0}), "outside"},     // target has 2 samples
      {Map(0, 1, {0, -2, 0}), "outside"},    // only kUnmapped may be negative
  };
  for (const Case& c : cases) {
    const absl::Status status = graph.AddMap(c.map, samples);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(status.message(), HasSubstr(c.message));
  }
  EXPECT_EQ(graph.maps().size(), 0u);
  EXPECT_EQ(graph.AddMap(Map(0, 1, {0, 0, 0}), {3, 2}).code(),
            absl::StatusCode::kInvalidArgument);  // samples_per_shape of wrong length

  ASSERT_TRUE(graph.AddMap(Map(0, 1, {1, kUnmapped, 0}), samples).ok());
  const absl::Status duplicate = graph.AddMap(Map(0, 1, {0, 0, 0}), samples);
  EXPECT_EQ(duplicate.code(), absl::StatusCode::kAlreadyExists);
  // The reverse direction is a different map.
  EXPECT_TRUE(graph.AddMap(Map(1, 0, {2, 2}), samples).ok());
  EXPECT_EQ(graph.maps().size(), 2u);
}

TEST(ModelGraphTest, FindAndIncidenceLists) {
  const std::vector<int> samples = {2, 2, 2, 2};
  ModelGraph graph(4);
  ASSERT_TRUE(graph.AddMap(Map(0, 1, {0, 1}, 2.0), samples).ok());
  ASSERT_TRUE(graph.AddMap(Map(2, 1, {1, 0}), samples).ok());
  ASSERT_TRUE(graph.AddMap(Map(1, 3, {1, 1}), samples).ok());
  const InitialMap* found = graph.Find(0, 1);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->weight, 2.0);
  EXPECT_EQ(found->map, (PointMap{0, 1}));
  EXPECT_EQ(graph.Find(1, 0), nullptr);
  EXPECT_EQ(graph.Find(-1, 0), nullptr);
  EXPECT_EQ(graph.Find(0, 9), nullptr);
  EXPECT_EQ(graph.Find(2, 1)->map, (PointMap{1, 0}));
  EXPECT_EQ(graph.in_maps(1), (std::vector<int>{0, 1}));
  EXPECT_EQ(graph.out_maps(1), (std::vector<int>{2}));
  EXPECT_TRUE(graph.in_maps(0).empty());
}

TEST(ModelGraphTest, AverageValenceIsTheMeanInDegree) {
  const int n = 5;
  const std::vector<int> samples(n, 1);
  ModelGraph graph(n);
  EXPECT_EQ(graph.AverageValence(), 0.0);
  // All ordered pairs: every shape has n - 1 maps entering it.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      ASSERT_TRUE(graph.AddMap(Map(i, j, {0}), samples).ok());
    }
  }
  EXPECT_DOUBLE_EQ(graph.AverageValence(), n - 1);
  double in_degrees = 0;
  for (int i = 0; i < n; ++i) in_degrees += graph.in_maps(i).size();
  EXPECT_DOUBLE_EQ(graph.AverageValence(), in_degrees / n);

  ModelGraph sparse(4);
  ASSERT_TRUE(sparse.AddMap(Map(0, 1, {0}), {1, 1, 1, 1}).ok());
  ASSERT_TRUE(sparse.AddMap(Map(1, 0, {0}), {1, 1, 1, 1}).ok());
  ASSERT_TRUE(sparse.AddMap(Map(2, 3, {0}), {1, 1, 1, 1}).ok());
  EXPECT_DOUBLE_EQ(sparse.AverageValence(), 3.0 / 4.0);
  EXPECT_EQ(ModelGraph(0).AverageValence(), 0.0);
}

TEST(ModelGraphTest, IsConnectedIgnoresDirections) {
  const std::vector<int> samples = {1, 1, 1, 1};
  ModelGraph graph(4);
  EXPECT_FALSE(graph.IsConnected());
  ASSERT_TRUE(graph.AddMap(Map(0, 1, {0}), samples).ok());
  ASSERT_TRUE(graph.AddMap(Map(2, 1, {0}), samples).ok());
  EXPECT_FALSE(graph.IsConnected());  // shape 3 isolated
  ASSERT_TRUE(graph.AddMap(Map(3, 2, {0}), samples).ok());
  // 0 -> 1 <- 2 <- 3: no directed path from 0 to 3, but weakly connected.
  EXPECT_TRUE(graph.IsConnected());

  ModelGraph two_parts(4);
  ASSERT_TRUE(two_parts.AddMap(Map(0, 1, {0}), samples).ok());
  ASSERT_TRUE(two_parts.AddMap(Map(3, 2, {0}), samples).ok());
  EXPECT_FALSE(two_parts.IsConnected());

  EXPECT_TRUE(ModelGraph(1).IsConnected());
  EXPECT_TRUE(ModelGraph(0).IsConnected());
}

}  // namespace
}  // namespace cmaps
