// The extremity-guided candidates on two generated humanoids (different meshes and
// poses of one figure, ground truth through template points): the unguided map comes
// first and is MatchShapes' own, the extremities are the figure's tips, and the best
// guided candidate is accurate against the ground truth.
#include "cmaps/initial/extremity_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "cmaps/collection/default_collection.h"
#include "cmaps/shape/shape.h"
#include "testing/small_spectra.h"

namespace cmaps {
namespace {

using test::SmallMatcher;
using test::SmallSpectrum;

struct Figures {
  std::vector<Shape> shapes;
  std::vector<ShapeSpectrum> spectra;
  std::vector<ShapeGroundTruth> truth;
};

Figures MakeFigures() {
  DefaultCollectionOptions options;
  options.num_shapes = 8;
  options.min_vertices = 1500;
  options.max_vertices = 2000;
  options.num_template_points = 200;
  absl::StatusOr<GeneratedCollection> collection = GenerateDefaultCollection(options);
  EXPECT_TRUE(collection.ok()) << collection.status();
  Figures out;
  for (const int s : {1, 2}) {
    PreprocessOptions preprocess;
    preprocess.num_samples = 128;
    absl::StatusOr<Shape> shape = PreprocessShape(collection->meshes[s], preprocess);
    EXPECT_TRUE(shape.ok()) << shape.status();
    absl::StatusOr<ShapeSpectrum> spectrum =
        ComputeShapeSpectrum(*shape, SmallSpectrum());
    EXPECT_TRUE(spectrum.ok()) << spectrum.status();
    out.shapes.push_back(*std::move(shape));
    out.spectra.push_back(*std::move(spectrum));
    out.truth.push_back(collection->ground_truth[s]);
  }
  return out;
}

// Mean over template points of the target distance between the image of the source
// point's sample and the true point's sample.
double SampleError(const Figures& f, const PointMap& map) {
  const Shape& source = f.shapes[0];
  const Shape& target = f.shapes[1];
  double total = 0.0;
  int count = 0;
  for (int k = 0; k < f.truth[0].num_template_points(); ++k) {
    const int image = map[source.vertex_to_sample[f.truth[0].template_to_vertex[k]]];
    if (image == kUnmapped) continue;
    total += target.distances(image,
                              target.vertex_to_sample[f.truth[1].template_to_vertex[k]]);
    ++count;
  }
  return count > 0 ? total / count : 1e9;
}

TEST(ExtremityMatcherTest, UnguidedFirstThenAccurateGuidedCandidates) {
  const Figures f = MakeFigures();
  const std::vector<int> source_tips = FindExtremities(f.shapes[0]);
  const std::vector<int> target_tips = FindExtremities(f.shapes[1]);
  // Head, hands and feet at least.
  EXPECT_GE(source_tips.size(), 5u);
  EXPECT_GE(target_tips.size(), 5u);
  const MatcherOptions matcher = SmallMatcher();
  const absl::StatusOr<std::vector<PairwiseMatch>> candidates =
      MatchCandidatesByExtremities(f.shapes[0], f.spectra[0], source_tips, f.shapes[1],
                                   f.spectra[1], target_tips, matcher);
  ASSERT_TRUE(candidates.ok()) << candidates.status();
  ASSERT_GE(candidates->size(), 2u);
  const absl::StatusOr<PairwiseMatch> unguided =
      MatchShapes(f.shapes[0], f.spectra[0], f.shapes[1], f.spectra[1], matcher);
  ASSERT_TRUE(unguided.ok());
  EXPECT_EQ((*candidates)[0].map, unguided->map);
  double best = 1e9;
  for (size_t c = 1; c < candidates->size(); ++c) {
    best = std::min(best, SampleError(f, (*candidates)[c].map));
  }
  EXPECT_LT(best, 0.08);
}

TEST(ExtremityMatcherTest, OptionsValidate) {
  EXPECT_TRUE(ExtremityMatcherOptions().Validate().ok());
  ExtremityMatcherOptions bad;
  bad.alternatives = 0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.extremities.radius = -1.0;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace cmaps
