// Tests of ground-truth initial maps with seeded corruption.
#include "cmaps/maps/corruption.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

constexpr int kWidth = 8;
constexpr int kHeight = 6;
constexpr int kVertices = kWidth * kHeight;

// A kWidth x kHeight grid of vertices, two triangles per cell.
TriangleMesh Grid() {
  TriangleMesh mesh;
  mesh.vertices.resize(kVertices, 3);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) mesh.vertices.row(y * kWidth + x) << x, y, 0;
  }
  std::vector<Eigen::Vector3i> faces;
  for (int y = 0; y + 1 < kHeight; ++y) {
    for (int x = 0; x + 1 < kWidth; ++x) {
      const int a = y * kWidth + x, b = a + 1, c = a + kWidth, d = c + 1;
      faces.emplace_back(a, b, c);
      faces.emplace_back(b, d, c);
    }
  }
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) mesh.faces.row(f) = faces[f].transpose();
  return mesh;
}

// Template point k is vertex k of every grid; its mirror flips x.
ShapeGroundTruth GridTruth(bool with_mirror) {
  ShapeGroundTruth truth;
  for (int v = 0; v < kVertices; ++v) truth.template_to_vertex.push_back(v);
  if (with_mirror) {
    std::vector<int> mirrored;
    for (int v = 0; v < kVertices; ++v) {
      mirrored.push_back((v / kWidth) * kWidth + (kWidth - 1 - v % kWidth));
    }
    truth.template_to_vertex_mirrored = mirrored;
  }
  return truth;
}

// Whether u and v lie on a common face (the 1-ring), read off the face list directly.
bool ShareFace(const TriangleMesh& mesh, int u, int v) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    bool has_u = false, has_v = false;
    for (int c = 0; c < 3; ++c) {
      has_u |= mesh.faces(f, c) == u;
      has_v |= mesh.faces(f, c) == v;
    }
    if (has_u && has_v) return true;
  }
  return false;
}

struct Fixture {
  std::vector<TriangleMesh> meshes = {Grid(), Grid(), Grid()};
  std::vector<ShapeGroundTruth> truth = {GridTruth(true), GridTruth(true),
                                         GridTruth(true)};
  std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 0}, {0, 2}, {2, 1}};
};

TEST(CorruptionTest, DefaultOptionsValidate) {
  EXPECT_TRUE(CorruptionOptions().Validate().ok());
  const double nan = std::nan("");
  for (const auto& change : std::vector<std::function<void(CorruptionOptions&)>>{
           [](CorruptionOptions& o) { o.wrong_fraction = -0.1; },
           [&](CorruptionOptions& o) { o.wrong_fraction = nan; },
           [](CorruptionOptions& o) { o.wrong_fraction = 1.5; },
           [](CorruptionOptions& o) {
             o.wrong_fraction = 0.6;
             o.jitter_fraction = 0.5;
           },
           [](CorruptionOptions& o) { o.jitter_rings = 0; },
           [](CorruptionOptions& o) { o.wrong_patch_rings = -1; },
           [](CorruptionOptions& o) { o.flip_fraction = 2; },
           [](CorruptionOptions& o) { o.weight = 0; },
       }) {
    CorruptionOptions options;
    change(options);
    EXPECT_FALSE(options.Validate().ok());
  }
}

TEST(CorruptionTest, WithoutCorruptionTheMapsAreTheGroundTruth) {
  Fixture f;
  CorruptionSummary summary;
  const absl::StatusOr<std::vector<VertexMap>> maps =
      MakeCorruptedMaps(f.meshes, f.truth, f.pairs, {}, &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 4u);
  for (size_t p = 0; p < maps->size(); ++p) {
    const VertexMap& map = (*maps)[p];
    EXPECT_EQ(map.source, f.pairs[p].first);
    EXPECT_EQ(map.target, f.pairs[p].second);
    EXPECT_EQ(map.source_vertices, f.truth[map.source].template_to_vertex);
    EXPECT_EQ(map.target_vertices, f.truth[map.target].template_to_vertex);
    EXPECT_EQ(map.weight, 1.0);
  }
  EXPECT_EQ(summary.rows, 4 * kVertices);
  EXPECT_EQ(summary.wrong_rows, 0);
}

TEST(CorruptionTest, WrongRowsAreExactlyTheFractionAndAllWrong) {
  Fixture f;
  CorruptionOptions options;
  options.wrong_fraction = 0.3;
  CorruptionSummary summary;
  const absl::StatusOr<std::vector<VertexMap>> maps =
      MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options, &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  const int expected = static_cast<int>(std::lround(0.3 * kVertices));
  for (const VertexMap& map : *maps) {
    int wrong = 0;
    for (int k = 0; k < kVertices; ++k) {
      ASSERT_GE(map.target_vertices[k], 0);
      ASSERT_LT(map.target_vertices[k], kVertices);
      EXPECT_EQ(map.source_vertices[k], k);
      wrong += map.target_vertices[k] != k;
    }
    EXPECT_EQ(wrong, expected);
  }
  EXPECT_EQ(summary.wrong_rows, 4 * expected);
}

// Whether u and v are within two edge steps (a common face, or a vertex sharing a face
// with both).
bool WithinTwoSteps(const TriangleMesh& mesh, int u, int v) {
  if (u == v || ShareFace(mesh, u, v)) return true;
  for (int w = 0; w < mesh.num_vertices(); ++w) {
    if (ShareFace(mesh, u, w) && ShareFace(mesh, w, v)) return true;
  }
  return false;
}

TEST(CorruptionTest, WrongPatchesMapARegionOntoARegion) {
  Fixture f;
  CorruptionOptions options;
  options.wrong_patch_rings = 1;
  // 3 rows: fewer than the closed 1-ring of any grid vertex, so one patch makes them.
  options.wrong_fraction = 3.0 / kVertices;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    options.seed = seed;
    CorruptionSummary summary;
    const absl::StatusOr<std::vector<VertexMap>> maps =
        MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options, &summary);
    ASSERT_TRUE(maps.ok()) << maps.status();
    EXPECT_EQ(summary.wrong_patches, 4);  // one per map
    EXPECT_EQ(summary.wrong_rows, 4 * 3);
    const TriangleMesh& mesh = f.meshes[0];
    for (const VertexMap& map : *maps) {
      std::vector<int> sources, targets;
      for (int k = 0; k < kVertices; ++k) {
        if (map.target_vertices[k] != k) {
          sources.push_back(k);
          targets.push_back(map.target_vertices[k]);
        }
      }
      // A patch target may by chance hit a row's own truth: at most 3 rows moved.
      ASSERT_LE(sources.size(), 3u);
      for (size_t a = 0; a < sources.size(); ++a) {
        for (size_t b = 0; b < a; ++b) {
          EXPECT_TRUE(WithinTwoSteps(mesh, sources[a], sources[b]));
          EXPECT_TRUE(WithinTwoSteps(mesh, targets[a], targets[b]));
        }
      }
    }
  }
  // Many patches: the count is still exact.
  options.wrong_fraction = 0.5;
  CorruptionSummary summary;
  ASSERT_TRUE(MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options, &summary).ok());
  EXPECT_EQ(summary.wrong_rows, 4 * kVertices / 2);
  EXPECT_GT(summary.wrong_patches, 4);
}

TEST(CorruptionTest, JitterStaysWithinTheRings) {
  Fixture f;
  for (const int rings : {1, 2}) {
    CorruptionOptions options;
    options.jitter_fraction = 0.5;
    options.jitter_rings = rings;
    const absl::StatusOr<std::vector<VertexMap>> maps =
        MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options);
    ASSERT_TRUE(maps.ok()) << maps.status();
    const TriangleMesh& mesh = f.meshes[0];
    for (const VertexMap& map : *maps) {
      int moved = 0;
      for (int k = 0; k < kVertices; ++k) {
        const int t = map.target_vertices[k];
        if (t == k) continue;
        ++moved;
        if (rings == 1) {
          EXPECT_TRUE(ShareFace(mesh, t, k)) << t << " " << k;
        } else {
          bool within_two = ShareFace(mesh, t, k);
          for (int w = 0; w < kVertices && !within_two; ++w) {
            within_two = ShareFace(mesh, t, w) && ShareFace(mesh, w, k);
          }
          EXPECT_TRUE(within_two) << t << " " << k;
        }
      }
      EXPECT_EQ(moved, kVertices / 2);  // every grid vertex has neighbours
    }
  }
}

TEST(CorruptionTest, FlippedMapsUseTheMirroredTruth) {
  Fixture f;
  CorruptionOptions options;
  options.flip_fraction = 0.5;
  CorruptionSummary summary;
  const absl::StatusOr<std::vector<VertexMap>> maps =
      MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options, &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  int flipped = 0;
  for (const VertexMap& map : *maps) {
    const bool is_truth = map.target_vertices == f.truth[map.target].template_to_vertex;
    const bool is_mirror =
        map.target_vertices == *f.truth[map.target].template_to_vertex_mirrored;
    EXPECT_TRUE(is_truth != is_mirror);
    flipped += is_mirror;
  }
  EXPECT_EQ(flipped, 2);
  EXPECT_EQ(summary.flipped_maps, 2);

  f.truth[1].template_to_vertex_mirrored.reset();
  options.flip_fraction = 1.0;
  const absl::StatusOr<std::vector<VertexMap>> missing =
      MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options);
  EXPECT_THAT(missing.status().message(), HasSubstr("no mirrored ground truth"));
}

TEST(CorruptionTest, DeterministicAndIndependentOfTheOtherPairs) {
  Fixture f;
  CorruptionOptions options;
  options.wrong_fraction = 0.2;
  options.jitter_fraction = 0.3;
  options.seed = 9;
  const auto a = MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options);
  const auto b = MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t p = 0; p < a->size(); ++p) {
    EXPECT_EQ((*a)[p].target_vertices, (*b)[p].target_vertices);
  }
  // The map 0 -> 2 alone is the same as within the larger set.
  const std::vector<std::pair<int, int>> one = {{0, 2}};
  const auto c = MakeCorruptedMaps(f.meshes, f.truth, one, options);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)[0].target_vertices, (*a)[2].target_vertices);
  options.seed = 10;
  const auto d = MakeCorruptedMaps(f.meshes, f.truth, f.pairs, options);
  EXPECT_NE((*d)[0].target_vertices, (*a)[0].target_vertices);
  // Different pairs get different corruption.
  EXPECT_NE((*a)[0].target_vertices, (*a)[2].target_vertices);
}

TEST(CorruptionTest, RejectsInconsistentInput) {
  Fixture f;
  EXPECT_FALSE(
      MakeCorruptedMaps(f.meshes, std::span(f.truth).first(2), f.pairs, {}).ok());
  const std::vector<std::pair<int, int>> self = {{1, 1}};
  EXPECT_FALSE(MakeCorruptedMaps(f.meshes, f.truth, self, {}).ok());
  const std::vector<std::pair<int, int>> out_of_range = {{0, 3}};
  EXPECT_FALSE(MakeCorruptedMaps(f.meshes, f.truth, out_of_range, {}).ok());
  Fixture shorter;
  shorter.truth[2].template_to_vertex.pop_back();
  EXPECT_THAT(MakeCorruptedMaps(shorter.meshes, shorter.truth, shorter.pairs, {})
                  .status()
                  .message(),
              HasSubstr("points, expected"));
  Fixture outside;
  outside.truth[1].template_to_vertex[3] = kVertices;
  EXPECT_THAT(MakeCorruptedMaps(outside.meshes, outside.truth, outside.pairs, {})
                  .status()
                  .message(),
              HasSubstr("outside"));
}

}  // namespace
}  // namespace cmaps
