// The matcher against known answers: a rigidly moved, scaled and re-ordered copy must
// be matched by the identity (through the vertex permutation); a mirrored copy of a
// bilaterally symmetric shape by the mirror-partner map, which is the only
// orientation-preserving isometry onto it (mapping each point to "itself" would be
// orientation-reversing, i.e. the left-right flip the orientation term must reject).
#include "cmaps/initial/pairwise_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cmaps/initial/descriptors.h"
#include "testing/initial_shapes.h"
#include "testing/small_spectra.h"

namespace cmaps {
namespace {

using test::MakeShape;
using test::MirrorPartners;
using test::MovedCopy;
using test::SmallMatcher;
using test::SmallSpectrum;
using test::SymmetricBlob;

struct Fixture {
  TriangleMesh mesh = SymmetricBlob(4);
  std::vector<int> partner = MirrorPartners(mesh);
};

// Mean distance (in units of the target's sqrt(area)) between the matcher's image of
// every source sample and `expected(sample vertex)` on the target.
template <typename Expected>
double MeanError(const Shape& source, const Shape& target, const PairwiseMatch& match,
                 Expected expected) {
  double total = 0.0;
  for (int s = 0; s < source.num_samples(); ++s) {
    const int image = match.vertex_images[s];
    EXPECT_GE(image, 0);
    if (image < 0) continue;
    const int truth = expected(source.samples[s]);
    total += (target.mesh.vertices.row(image) - target.mesh.vertices.row(truth)).norm();
  }
  return total / source.num_samples() / target.scale;
}

TEST(PairwiseMatcherTest, DefaultsValidate) {
  EXPECT_TRUE(MatcherOptions().Validate().ok());
  EXPECT_TRUE(SpectrumOptions().Validate().ok());
  MatcherOptions bad;
  bad.functional_map.descriptor_weight = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(PairwiseMatcherTest, WksIsInvariantToRigidMotionScaleAndOrder) {
  Fixture f;
  std::vector<int> perm;
  const TriangleMesh moved = MovedCopy(f.mesh, false, 2.5, &perm);
  auto a = ComputeShapeSpectrum(f.mesh, {}, SmallSpectrum());
  auto b = ComputeShapeSpectrum(moved, {}, SmallSpectrum());
  ASSERT_TRUE(a.ok() && b.ok());
  for (int i = 0; i < 60; ++i) {
    EXPECT_NEAR(a->basis.eigenvalues[i], b->basis.eigenvalues[i],
                1e-7 * (1 + a->basis.eigenvalues[i]));
  }
  auto wa = WaveKernelSignature(a->basis);
  auto wb = WaveKernelSignature(b->basis);
  ASSERT_TRUE(wa.ok() && wb.ok());
  double worst = 0.0;
  for (int v = 0; v < f.mesh.num_vertices(); ++v) {
    const int ca = a->laplacian.vertex_to_component[v];
    const int cb = b->laplacian.vertex_to_component[perm[v]];
    worst = std::max(worst, (wa->row(ca) - wb->row(cb)).norm() / wa->row(ca).norm());
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(PairwiseMatcherTest, MovedCopyIsMatchedByTheIdentity) {
  Fixture f;
  std::vector<int> perm;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(MovedCopy(f.mesh, false, 2.5, &perm), 100, 17);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  auto match = MatchShapes(source, *ss, target, *ts, SmallMatcher());
  ASSERT_TRUE(match.ok()) << match.status();
  const double error = MeanError(source, target, *match, [&](int v) { return perm[v]; });
  const double flipped =
      MeanError(source, target, *match, [&](int v) { return perm[f.partner[v]]; });
  std::printf("identity error %.4f, against the flip %.4f, weight %.3f\n", error, flipped,
              match->weight);
  EXPECT_LT(error, 0.01);
  EXPECT_GT(flipped, 0.1);
  int exact = 0;
  for (int s = 0; s < source.num_samples(); ++s) {
    exact += match->vertex_images[s] == perm[source.samples[s]];
  }
  EXPECT_GE(exact, 90);
  // Snapped to the target's samples: the sample whose cell holds the image.
  for (int s = 0; s < source.num_samples(); ++s) {
    EXPECT_EQ(match->map[s], target.vertex_to_sample[match->vertex_images[s]]);
  }
  // The weight sees only the snapping to the target's (differently placed) samples;
  // a scrambled map of the same samples is far less isometric.
  PointMap scrambled = match->map;
  std::rotate(scrambled.begin(), scrambled.begin() + 37, scrambled.end());
  EXPECT_LT(match->distortion, 0.05);
  EXPECT_GT(SampleMapDistortion(source, target, scrambled), 4 * match->distortion);
  EXPECT_NEAR(match->weight, std::exp(-match->distortion / 0.05), 1e-12);
}

TEST(PairwiseMatcherTest, MirroredCopyIsMatchedByMirrorPartners) {
  Fixture f;
  std::vector<int> perm;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(MovedCopy(f.mesh, true, 0.4, &perm), 100, 5);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  auto match = MatchShapes(source, *ss, target, *ts, SmallMatcher());
  ASSERT_TRUE(match.ok()) << match.status();
  // Target vertex perm[partner[v]] sits where v would be after mirroring back.
  const double error =
      MeanError(source, target, *match, [&](int v) { return perm[f.partner[v]]; });
  const double to_itself =
      MeanError(source, target, *match, [&](int v) { return perm[v]; });
  std::printf("mirror-partner error %.4f, against 'itself' %.4f\n", error, to_itself);
  EXPECT_LT(error, 0.01);
  EXPECT_GT(to_itself, 0.1);
}

// Without extra starts the matcher is the single start: its P is FitFunctionalMap
// followed by ZoomOut, computed here by hand with functional_map.h's double-precision
// ZoomOut. The matcher's ZoomOut searches in float (internal/spectral_zoomout.h), so
// the two agree up to float rounding.
TEST(PairwiseMatcherTest, WithoutExtraStartsPIsTheSingleStartFunctionalMap) {
  Fixture f;
  TriangleMesh stretched = f.mesh;
  stretched.vertices.col(1) *= 1.4;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(stretched, 100, 3);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  const MatcherOptions options = SmallMatcher();
  auto initial = FitFunctionalMap(*ss, *ts, options.functional_map);
  ASSERT_TRUE(initial.ok());
  auto expected = ZoomOut(*ss, *ts, *initial, options.zoomout);
  ASSERT_TRUE(expected.ok());
  auto match = MatchShapes(source, *ss, target, *ts, options);
  ASSERT_TRUE(match.ok()) << match.status();
  ASSERT_EQ(match->functional_map.rows(), expected->rows());
  ASSERT_EQ(match->functional_map.cols(), expected->cols());
  EXPECT_LT((match->functional_map - *expected).cwiseAbs().maxCoeff(),
            1e-5 * expected->cwiseAbs().maxCoeff());
}

// A ZoomOut final size below the initial basis leaves the initial map as it is (as
// functional_map.h's ZoomOut does), and the read-off uses all of its functions.
TEST(PairwiseMatcherTest, AFinalSizeBelowTheInitialBasisKeepsTheInitialMap) {
  Fixture f;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(f.mesh, 100, 5);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  MatcherOptions options = SmallMatcher();
  options.zoomout.final_size = 8;  // the initial basis has 30 functions
  auto initial = FitFunctionalMap(*ss, *ts, options.functional_map);
  ASSERT_TRUE(initial.ok());
  ASSERT_EQ(initial->rows(), 30);
  auto match = MatchShapes(source, *ss, target, *ts, options);
  ASSERT_TRUE(match.ok()) << match.status();
  EXPECT_EQ(match->functional_map, *initial);
  int mapped = 0;
  for (const int t : match->map) mapped += t >= 0;
  EXPECT_GT(mapped, source.num_samples() / 2);
}

// Multi-start: the kept map is the least distorted of the candidates, each of which
// is computed here on its own (a single start in that basis), on a pair that is not
// isometric (the target stretched by 1.6 along one axis).
TEST(PairwiseMatcherTest, MultiStartKeepsTheLeastDistortedCandidate) {
  Fixture f;
  TriangleMesh stretched = f.mesh;
  stretched.vertices.col(0) *= 1.6;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(stretched, 100, 11);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  std::vector<double> single;
  for (const int size : {30, 12, 6}) {
    MatcherOptions options = SmallMatcher();
    options.functional_map.basis_size = size;
    auto match = MatchShapes(source, *ss, target, *ts, options);
    ASSERT_TRUE(match.ok()) << match.status();
    EXPECT_NEAR(match->distortion, SampleMapDistortion(source, target, match->map),
                1e-12);
    single.push_back(match->distortion);
  }
  MatcherOptions multi = SmallMatcher();
  multi.extra_basis_sizes = {12, 6, 30, 45};  // 30 and 45: not below 30, skipped
  multi.selection_size = 60;                  // compared at the final size
  auto match = MatchShapes(source, *ss, target, *ts, multi);
  ASSERT_TRUE(match.ok()) << match.status();
  std::printf("single starts %.4f %.4f %.4f, multi-start %.4f\n", single[0], single[1],
              single[2], match->distortion);
  EXPECT_DOUBLE_EQ(match->distortion, *std::min_element(single.begin(), single.end()));

  MatcherOptions bad = SmallMatcher();
  bad.extra_basis_sizes = {1};
  EXPECT_FALSE(bad.Validate().ok());
  bad.extra_basis_sizes = {201};
  EXPECT_FALSE(bad.Validate().ok());
  bad.extra_basis_sizes = {10};
  bad.selection_size = 1;
  EXPECT_FALSE(bad.Validate().ok());
}

// Landmarks decide what the descriptors cannot: without the orientation term, the
// moved copy of the symmetric blob has two isometric answers (the identity and the
// left-right flip). A guide of 12 correspondences of either one gives that one.
TEST(PairwiseMatcherTest, AGuideChoosesBetweenTheIdentityAndTheFlip) {
  Fixture f;
  std::vector<int> perm;
  const Shape source = MakeShape(f.mesh, 100);
  const Shape target = MakeShape(MovedCopy(f.mesh, false, 1.3, &perm), 100, 17);
  auto ss = ComputeShapeSpectrum(source, SmallSpectrum());
  auto ts = ComputeShapeSpectrum(target, SmallSpectrum());
  ASSERT_TRUE(ss.ok() && ts.ok());
  MatcherOptions options = SmallMatcher();
  options.functional_map.orientation_weight = 0.0;
  const auto identity = [&](int v) { return perm[v]; };
  const auto flip = [&](int v) { return perm[f.partner[v]]; };
  for (const bool follow_flip : {false, true}) {
    PointMap guide(source.num_samples(), kUnmapped);
    for (int s = 0; s < source.num_samples(); s += 8) {  // 13 of the 100 samples
      const int v = source.samples[s];
      guide[s] = target.vertex_to_sample[follow_flip ? flip(v) : identity(v)];
    }
    auto match = MatchShapes(source, *ss, target, *ts, options, guide);
    ASSERT_TRUE(match.ok()) << match.status();
    const double to_identity = MeanError(source, target, *match, identity);
    const double to_flip = MeanError(source, target, *match, flip);
    std::printf("guide of the %s: error %.4f to the identity, %.4f to the flip\n",
                follow_flip ? "flip" : "identity", to_identity, to_flip);
    EXPECT_LT(follow_flip ? to_flip : to_identity, 0.01);
    EXPECT_GT(follow_flip ? to_identity : to_flip, 0.1);
  }
  EXPECT_EQ(
      MatchShapes(source, *ss, target, *ts, options, PointMap(3, 0)).status().code(),
      absl::StatusCode::kInvalidArgument);
}

TEST(PairwiseMatcherTest, RejectsSpectraOfOtherShapes) {
  Fixture f;
  const Shape a = MakeShape(f.mesh, 50);
  const Shape b = MakeShape(test::OctahedronSphere(3), 50);
  auto sa = ComputeShapeSpectrum(a, SmallSpectrum());
  ASSERT_TRUE(sa.ok());
  EXPECT_EQ(MatchShapes(a, *sa, b, *sa, SmallMatcher()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cmaps
