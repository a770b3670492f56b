// GuidedInitialMaps on a case with a known answer: three rigidly moved copies of a
// bilaterally symmetric blob, matched without the orientation term, so that the
// matcher alone cannot tell the identity from the left-right flip. The user's sparse
// maps (20 keypoints, one of them wrong) say "flip" between copy 0 and the others and
// "identity" between copies 1 and 2 (consistent: two flips are the identity) on three
// of the six ordered pairs; the guided maps must give that answer on
// every ordered pair (the three the user did not give are read back) and every sample.
#include "cmaps/pipeline/guided_initial_maps.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "testing/initial_shapes.h"

namespace cmaps {
namespace {

struct Copies {
  TriangleMesh blob = test::SymmetricBlob(4);
  std::vector<int> partner = test::MirrorPartners(blob);
  std::vector<Shape> shapes;
  std::vector<std::vector<int>> from_blob;  // from_blob[c][v]: vertex of copy c

  Copies() {
    for (int c = 0; c < 3; ++c) {
      std::vector<int> perm;
      TriangleMesh mesh = test::MovedCopy(blob, false, 1.0 + 0.3 * c, &perm, 7 + c);
      mesh.name = "copy" + std::to_string(c);
      shapes.push_back(test::MakeShape(std::move(mesh), 100, 11 * c));
      from_blob.push_back(perm);
    }
  }
  // The expected image on copy b of vertex u of copy a.
  int Expected(int a, int b, int u) const {
    int v = 0;
    while (from_blob[a][v] != u) ++v;
    const bool flip = (a == 0) != (b == 0);
    return from_blob[b][flip ? partner[v] : v];
  }
};

TEST(GuidedInitialMapsTest, SparseGuidesDecideEveryPairsSymmetry) {
  const Copies copies;
  const std::vector<Shape>& shapes = copies.shapes;
  std::vector<int> samples(3, 100);
  ModelGraph user(3);
  std::mt19937 random(5);
  for (const auto& [a, b] : {std::pair{0, 1}, {1, 2}, {2, 0}}) {
    // The same keypoints on every shape, as a landmark tool gives them: 10 vertices of
    // the blob and their mirror partners, at their nearest samples.
    InitialMap map{a, b, 1.0, PointMap(100, kUnmapped)};
    for (int k = 0; k < 10; ++k) {
      const int blob_vertex = 97 * k + 3;
      for (const int v : {blob_vertex, copies.partner[blob_vertex]}) {
        const int u = copies.from_blob[a][v];
        map.map[shapes[a].vertex_to_sample[u]] =
            shapes[b].vertex_to_sample[copies.Expected(a, b, u)];
      }
    }
    // One wrong correspondence per map.
    map.map[shapes[a].vertex_to_sample[copies.from_blob[a][500]]] =
        static_cast<int>(random() % 100);
    ASSERT_TRUE(user.AddMap(std::move(map), samples).ok());
  }
  GuidedInitialMapsOptions options;
  options.initial.spectrum.eigen.num_eigenpairs = 60;
  options.initial.spectrum.operator_size = 30;
  options.initial.spectrum.num_points = 400;
  options.initial.matcher.zoomout.final_size = 60;
  options.initial.matcher.functional_map.orientation_weight = 0.0;
  InitialMapSummary summary;
  const absl::StatusOr<ModelGraph> guided = GuidedInitialMaps(
      user, shapes, CollectionSigma(shapes), options, nullptr, &summary);
  ASSERT_TRUE(guided.ok()) << guided.status();
  ASSERT_EQ(guided->maps().size(), 6u);
  EXPECT_TRUE(summary.all_pairs);
  for (const InitialMap& map : guided->maps()) {
    const Shape& source = shapes[map.source];
    const Shape& target = shapes[map.target];
    double error = 0.0;
    for (int s = 0; s < 100; ++s) {
      ASSERT_NE(map.map[s], kUnmapped);
      const int expected = copies.Expected(map.source, map.target, source.samples[s]);
      error += (target.mesh.vertices.row(target.samples[map.map[s]]) -
                target.mesh.vertices.row(expected))
                   .norm() /
               target.scale;
    }
    EXPECT_LT(error / 100, 0.05) << map.source << " -> " << map.target;
    EXPECT_GT(map.weight, 0.0);
  }
}

TEST(GuidedInitialMapsTest, RefusesAGraphOfAnotherCollection) {
  const Copies copies;
  EXPECT_EQ(GuidedInitialMaps(ModelGraph(2), copies.shapes, 0.05, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cmaps
