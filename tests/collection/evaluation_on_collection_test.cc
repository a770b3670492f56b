// Integration of the default collection with the evaluation protocol: the ground-truth
// map scores zero, the mirror map scores zero only once flips are forgiven, and its
// plain errors are the distances between points and their mirror images. Distances
// are shortest edge paths (an independent stand-in for geodesics).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <queue>
#include <set>

#include "cmaps/collection/default_collection.h"
#include "cmaps/eval/error_summary.h"
#include "cmaps/eval/map_evaluation.h"

namespace cmaps {
namespace {

TargetDistanceFn EdgePathDistances(const TriangleMesh& mesh) {
  auto neighbors = std::make_shared<std::vector<std::vector<int>>>(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      (*neighbors)[mesh.faces(f, c)].push_back(mesh.faces(f, (c + 1) % 3));
      (*neighbors)[mesh.faces(f, (c + 1) % 3)].push_back(mesh.faces(f, c));
    }
  }
  return [&mesh, neighbors](int source) {
    Eigen::VectorXd d = Eigen::VectorXd::Constant(mesh.num_vertices(), INFINITY);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[source] = 0.0;
    queue.push({0.0, source});
    while (!queue.empty()) {
      const auto [dist, v] = queue.top();
      queue.pop();
      if (dist > d[v]) continue;
      for (const int w : (*neighbors)[v]) {
        const double nd = dist + (mesh.vertices.row(v) - mesh.vertices.row(w)).norm();
        if (nd < d[w]) {
          d[w] = nd;
          queue.push({nd, w});
        }
      }
    }
    return d;
  };
}

TEST(EvaluationOnCollectionTest, TrueMapIsPerfectAndMirrorIsForgivenOnlyAsAFlip) {
  DefaultCollectionOptions options;
  options.num_shapes = 8;
  options.min_vertices = 1500;
  options.max_vertices = 2000;
  options.num_template_points = 400;
  absl::StatusOr<GeneratedCollection> collection = GenerateDefaultCollection(options);
  ASSERT_TRUE(collection.ok()) << collection.status();
  const TriangleMesh& source = collection->meshes[1];
  const TriangleMesh& target = collection->meshes[2];
  const ShapeGroundTruth& gt_source = collection->ground_truth[1];
  const ShapeGroundTruth& gt_target = collection->ground_truth[2];
  const double sqrt_area = std::sqrt(SurfaceArea(target));
  const TargetDistanceFn distances = EdgePathDistances(target);

  // Maps defined on the ground-truth vertices only (others unmapped): the truth, and
  // the truth composed with the left-right flip.
  std::vector<int> truth(source.num_vertices(), -1), flipped(source.num_vertices(), -1);
  for (int k = 0; k < gt_source.num_template_points(); ++k) {
    truth[gt_source.template_to_vertex[k]] = gt_target.template_to_vertex[k];
    flipped[gt_source.template_to_vertex[k]] =
        (*gt_target.template_to_vertex_mirrored)[k];
  }
  absl::StatusOr<MapErrors> exact = EvaluateVertexMap(
      truth, gt_source, gt_target, target.num_vertices(), sqrt_area, distances);
  ASSERT_TRUE(exact.ok()) << exact.status();
  // Two template points can share a source vertex but not a target one: those few
  // score the distance between their target vertices, all others zero.
  const ErrorSummary exact_summary = SummarizeErrors(exact->errors);
  EXPECT_GT(exact_summary.cumulative[0], 0.9);
  EXPECT_GT(exact_summary.fraction_under_005, 0.99);
  EXPECT_EQ(exact->num_unmapped, 0);
  std::set<int> images(truth.begin(), truth.end());
  images.erase(-1);
  EXPECT_EQ(exact->num_distance_solves, static_cast<int>(images.size()));

  absl::StatusOr<MapErrors> mirror = EvaluateVertexMap(
      flipped, gt_source, gt_target, target.num_vertices(), sqrt_area, distances);
  ASSERT_TRUE(mirror.ok()) << mirror.status();
  const ErrorSummary plain = SummarizeErrors(mirror->errors);
  const ErrorSummary forgiven = SummarizeErrors(mirror->symmetric_errors);
  EXPECT_GT(forgiven.fraction_under_005, 0.99);
  EXPECT_GT(plain.mean, 5.0 * forgiven.mean + 0.03);
  EXPECT_LT(plain.fraction_under_025,
            0.6);  // measured 0.36: limbs land on the other side
}

}  // namespace
}  // namespace cmaps
