// Tests of map errors on a flat grid, where the geodesic distance is the Euclidean one
// and every error can be computed by hand.
#include "cmaps/eval/map_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

// An n x n grid in the plane z = 0 with spacing h, vertex id = y * n + x.
TriangleMesh FlatGrid(int n, double h) {
  TriangleMesh mesh;
  mesh.name = "grid";
  mesh.vertices.resize(n * n, 3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) mesh.vertices.row(y * n + x) << x * h, y * h, 0.0;
  }
  mesh.faces.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < n; ++y) {
    for (int x = 0; x + 1 < n; ++x) {
      const int v = y * n + x;
      mesh.faces.row(f++) << v, v + 1, v + n + 1;
      mesh.faces.row(f++) << v, v + n + 1, v + n;
    }
  }
  return mesh;
}

class FlatGridTest : public ::testing::Test {
 protected:
  static constexpr int kN = 11;
  static constexpr double kH = 0.3;

  void SetUp() override {
    grid_ = FlatGrid(kN, kH);
    sqrt_area_ = std::sqrt(SurfaceArea(grid_));
    // On a plane the geodesic is the straight segment.
    distances_ = [this](int v) {
      ++calls_;
      called_.insert(v);
      Eigen::VectorXd d(grid_.num_vertices());
      for (int u = 0; u < grid_.num_vertices(); ++u) {
        d[u] = (grid_.vertices.row(u) - grid_.vertices.row(v)).norm();
      }
      return d;
    };
  }

  int Id(int x, int y) const { return y * kN + x; }

  TriangleMesh grid_;
  double sqrt_area_ = 0.0;
  TargetDistanceFn distances_;
  int calls_ = 0;
  std::set<int> called_;
};

TEST_F(FlatGridTest, AreaIsTheSquare) { EXPECT_NEAR(sqrt_area_, (kN - 1) * kH, 1e-12); }

TEST_F(FlatGridTest, ShiftedMapHasErrorOfOneStep) {
  // T moves every vertex one column right (the last column stays).
  std::vector<int> map(kN * kN);
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) map[Id(x, y)] = Id(std::min(x + 1, kN - 1), y);
  }
  ShapeGroundTruth truth;
  truth.template_to_vertex = {Id(0, 0), Id(4, 7), Id(10, 3), Id(5, 5)};
  absl::StatusOr<MapErrors> result =
      EvaluateVertexMap(map, truth, truth, kN * kN, sqrt_area_, distances_);
  ASSERT_TRUE(result.ok()) << result.status();
  const double step = 1.0 / (kN - 1);  // h / ((n - 1) h)
  EXPECT_NEAR(result->errors[0], step, 1e-12);
  EXPECT_NEAR(result->errors[1], step, 1e-12);
  EXPECT_NEAR(result->errors[2], 0.0, 1e-12);
  EXPECT_NEAR(result->errors[3], step, 1e-12);
  EXPECT_TRUE(result->symmetric_errors.empty());
  EXPECT_EQ(result->num_unmapped, 0);
  EXPECT_EQ(result->num_distance_solves, 4);
}

TEST_F(FlatGridTest, DifferentSourceAndTargetTemplates) {
  // Source = grid, target = the same grid with its vertices listed in reverse, so the
  // target ground truth differs from the source's; the map is the true one except for
  // template point 1, sent two rows up and one column left: error sqrt(5) h / sqrt(A).
  const int num = kN * kN;
  std::vector<int> map(num);
  for (int v = 0; v < num; ++v) map[v] = num - 1 - v;  // exact map into the target ids
  ShapeGroundTruth source, target;
  source.template_to_vertex = {Id(2, 2), Id(6, 3), Id(9, 9)};
  for (int v : source.template_to_vertex)
    target.template_to_vertex.push_back(num - 1 - v);
  map[Id(6, 3)] = num - 1 - Id(5, 5);
  // Distances on the reversed target: vertex u of the target is grid vertex num-1-u.
  TargetDistanceFn reversed = [&](int u) {
    const Eigen::VectorXd d = distances_(num - 1 - u);
    return Eigen::VectorXd(d.reverse());
  };
  absl::StatusOr<MapErrors> result =
      EvaluateVertexMap(map, source, target, num, sqrt_area_, reversed);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NEAR(result->errors[0], 0.0, 1e-12);
  EXPECT_NEAR(result->errors[1], std::sqrt(5.0) * kH / sqrt_area_, 1e-12);
  EXPECT_NEAR(result->errors[2], 0.0, 1e-12);
}

TEST_F(FlatGridTest, SymmetricErrorForgivesTheMirror) {
  // Mirror x -> n-1-x. The map is the mirror itself: the plain error is the distance
  // between a point and its mirror, |2x - (n-1)| h; the tolerant error is 0.
  std::vector<int> map(kN * kN);
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) map[Id(x, y)] = Id(kN - 1 - x, y);
  }
  ShapeGroundTruth source, target;
  source.template_to_vertex = {Id(0, 0), Id(3, 8), Id(5, 2)};
  target.template_to_vertex = source.template_to_vertex;
  target.template_to_vertex_mirrored = std::vector<int>{Id(10, 0), Id(7, 8), Id(5, 2)};
  absl::StatusOr<MapErrors> result =
      EvaluateVertexMap(map, source, target, kN * kN, sqrt_area_, distances_);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NEAR(result->errors[0], 10 * kH / sqrt_area_, 1e-12);
  EXPECT_NEAR(result->errors[1], 4 * kH / sqrt_area_, 1e-12);
  EXPECT_NEAR(result->errors[2], 0.0, 1e-12);
  EXPECT_THAT(result->symmetric_errors, ElementsAre(0.0, 0.0, 0.0));

  // A map off by one column from the truth and by nine from the mirror: min is 1 step.
  map.assign(kN * kN, Id(1, 0));
  source.template_to_vertex = {Id(0, 0)};
  target.template_to_vertex = {Id(0, 0)};
  target.template_to_vertex_mirrored = std::vector<int>{Id(10, 0)};
  result = EvaluateVertexMap(map, source, target, kN * kN, sqrt_area_, distances_);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NEAR(result->errors[0], kH / sqrt_area_, 1e-12);
  EXPECT_NEAR(result->symmetric_errors[0], kH / sqrt_area_, 1e-12);
}

TEST_F(FlatGridTest, GroupsSolvesByImageAndMarksUnmapped) {
  // Every vertex maps to one of three sample vertices; many template points.
  const std::vector<int> samples = {Id(0, 0), Id(10, 10), Id(5, 5)};
  std::vector<int> map(kN * kN);
  for (int v = 0; v < kN * kN; ++v) map[v] = samples[v % 3];
  map[Id(1, 1)] = -1;
  ShapeGroundTruth truth;
  for (int v = 0; v < kN * kN; ++v) truth.template_to_vertex.push_back(v);
  absl::StatusOr<MapErrors> result =
      EvaluateVertexMap(map, truth, truth, kN * kN, sqrt_area_, distances_);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->num_distance_solves, 3);
  EXPECT_EQ(calls_, 3);
  EXPECT_EQ(called_, std::set<int>(samples.begin(), samples.end()));
  EXPECT_EQ(result->num_unmapped, 1);
  EXPECT_EQ(result->errors[Id(1, 1)], kInf);
  // Vertex (7, 2) = id 29 maps to samples[29 % 3 = 2] = (5, 5): distance sqrt(4 + 9) h.
  EXPECT_NEAR(result->errors[Id(7, 2)], std::sqrt(13.0) * kH / sqrt_area_, 1e-12);
}

TEST_F(FlatGridTest, RejectsInconsistentInput) {
  std::vector<int> map(kN * kN, 0);
  ShapeGroundTruth truth;
  truth.template_to_vertex = {0, 1};
  ShapeGroundTruth other;
  other.template_to_vertex = {0};
  const int n = kN * kN;
  EXPECT_FALSE(EvaluateVertexMap(map, truth, other, n, sqrt_area_, distances_).ok());
  EXPECT_FALSE(EvaluateVertexMap(map, truth, truth, n, 0.0, distances_).ok());
  EXPECT_FALSE(EvaluateVertexMap(map, truth, truth, n, std::nan(""), distances_).ok());
  EXPECT_FALSE(EvaluateVertexMap(map, truth, truth, n, sqrt_area_, nullptr).ok());
  ShapeGroundTruth out_of_range;
  out_of_range.template_to_vertex = {0, n};
  EXPECT_FALSE(
      EvaluateVertexMap(map, out_of_range, truth, n, sqrt_area_, distances_).ok());
  EXPECT_FALSE(
      EvaluateVertexMap(map, truth, out_of_range, n, sqrt_area_, distances_).ok());
  map[1] = n;  // image out of range
  absl::StatusOr<MapErrors> bad_image =
      EvaluateVertexMap(map, truth, truth, n, sqrt_area_, distances_);
  ASSERT_FALSE(bad_image.ok());
  EXPECT_THAT(bad_image.status().message(), HasSubstr("maps to"));
  map[1] = 0;
  TargetDistanceFn short_field = [](int) { return Eigen::VectorXd::Zero(3).eval(); };
  EXPECT_FALSE(EvaluateVertexMap(map, truth, truth, n, sqrt_area_, short_field).ok());
  TargetDistanceFn nan_field = [n](int) {
    return Eigen::VectorXd::Constant(n, std::nan("")).eval();
  };
  EXPECT_FALSE(EvaluateVertexMap(map, truth, truth, n, sqrt_area_, nan_field).ok());
  ShapeGroundTruth bad_mirror = truth;
  bad_mirror.template_to_vertex_mirrored = std::vector<int>{0};
  EXPECT_FALSE(EvaluateVertexMap(map, truth, bad_mirror, n, sqrt_area_, distances_).ok());
}

TEST(SampleMapToVertexMapTest, SnapsEveryVertexToItsNearestSample) {
  // Source: 6 vertices, samples at vertices {0, 4}; vertices 0-2 nearest to sample 0,
  // 3-4 to sample 1, vertex 5 has none. Target samples are vertices {7, 2, 9}.
  const std::vector<int> vertex_to_sample = {0, 0, 0, 1, 1, -1};
  const std::vector<int> sample_map = {2, 0};
  const std::vector<int> target_samples = {7, 2, 9};
  absl::StatusOr<std::vector<int>> map =
      SampleMapToVertexMap(vertex_to_sample, sample_map, target_samples);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_THAT(*map, ElementsAre(9, 9, 9, 7, 7, -1));

  const std::vector<int> unmapped_sample = {-1, 1};
  map = SampleMapToVertexMap(vertex_to_sample, unmapped_sample, target_samples);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_THAT(*map, ElementsAre(-1, -1, -1, 2, 2, -1));

  const std::vector<int> bad_sample = {0, 2};
  EXPECT_FALSE(SampleMapToVertexMap(bad_sample, sample_map, target_samples).ok());
  const std::vector<int> bad_image = {3, 0};
  EXPECT_FALSE(SampleMapToVertexMap(vertex_to_sample, bad_image, target_samples).ok());
  const std::vector<int> bad_target = {7, -2, 9};
  EXPECT_FALSE(SampleMapToVertexMap(vertex_to_sample, sample_map, bad_target).ok());
}

}  // namespace
}  // namespace cmaps
