// MapOrientation against known answers on the bilaterally symmetric blob and a rigidly
// moved, re-ordered copy: the identity keeps orientation (+1), the left-right flip (each
// point to its mirror partner, as isometric as the identity) reverses it (-1), and a
// map of random images has no orientation (near 0). A mirrored copy (x -> -x) reverses
// the answers: the identity onto it is the mirror, the partner map the right one.
#include "cmaps/initial/map_orientation.h"

#include <gtest/gtest.h>

#include <random>

#include "testing/initial_shapes.h"

namespace cmaps {
namespace {

struct Pair {
  Shape source, target;
  SampleFrames source_frames, target_frames;
  std::vector<int> perm;  // target vertex perm[v] is source vertex v
};

Pair MakePair(bool mirror) {
  Pair p;
  const TriangleMesh blob = test::SymmetricBlob(4);
  p.source = test::MakeShape(blob, 150);
  p.target = test::MakeShape(test::MovedCopy(blob, mirror, 1.7, &p.perm), 150, 23);
  p.source_frames = ComputeSampleFrames(p.source, *BuildCotanLaplacian(p.source.mesh));
  p.target_frames = ComputeSampleFrames(p.target, *BuildCotanLaplacian(p.target.mesh));
  return p;
}

// The sample map sending each source sample to the target sample nearest to
// `image(vertex)`.
template <typename Image>
PointMap SampleMap(const Pair& p, Image image) {
  PointMap map(p.source.num_samples());
  for (int s = 0; s < p.source.num_samples(); ++s) {
    map[s] = p.target.vertex_to_sample[image(p.source.samples[s])];
  }
  return map;
}

TEST(MapOrientationTest, IdentityKeepsAndFlipReversesOrientation) {
  for (const bool mirror : {false, true}) {
    const Pair p = MakePair(mirror);
    const std::vector<int> partner = test::MirrorPartners(p.source.mesh);
    const OrientationScore identity = MapOrientation(
        p.source_frames, p.target_frames, SampleMap(p, [&](int v) { return p.perm[v]; }));
    const OrientationScore flip =
        MapOrientation(p.source_frames, p.target_frames,
                       SampleMap(p, [&](int v) { return p.perm[partner[v]]; }));
    std::printf("mirror %d: identity %.3f (%lld triples), flip %.3f\n", mirror,
                identity.score, static_cast<long long>(identity.triples), flip.score);
    EXPECT_GT(identity.triples, 150);
    EXPECT_NEAR(identity.score, mirror ? -1.0 : 1.0, 0.2);
    EXPECT_NEAR(flip.score, mirror ? 1.0 : -1.0, 0.2);
  }
}

TEST(MapOrientationTest, RandomImagesAndEmptyMapsHaveNoOrientation) {
  const Pair p = MakePair(false);
  std::mt19937 random(3);
  PointMap map(p.source.num_samples());
  for (int& t : map) t = static_cast<int>(random() % p.target.num_samples());
  // Random images are rarely near each other: few triples, and no sign preferred.
  const OrientationScore scrambled =
      MapOrientation(p.source_frames, p.target_frames, map);
  EXPECT_LT(std::abs(scrambled.score), 0.5);
  const OrientationScore empty = MapOrientation(
      p.source_frames, p.target_frames, PointMap(p.source.num_samples(), kUnmapped));
  EXPECT_EQ(empty.triples, 0);
  EXPECT_EQ(empty.score, 0.0);
}

}  // namespace
}  // namespace cmaps
