// The outer loop of Sec. 2.2-2.3 (cmaps/pipeline/consistent_maps.h): base selection
// (FirstBaseShape, NextBaseShape), the order in which ComputeConsistentMaps adds bases,
// its stopping rules, what it returns, and its refusals; on noisy copies of one point
// cloud, whose true maps are known.
#include "cmaps/pipeline/consistent_maps.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "absl/strings/match.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

using test::Collection;
using test::MakeCollection;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<int> Counts(const Collection& c) {
  std::vector<int> counts;
  for (const Shape& s : c.shapes) counts.push_back(s.num_samples());
  return counts;
}

// Initial maps on a ring in both directions plus chords i -> i + 2, true except for a
// fraction `wrong` of random images; maps leaving shape `heavy` weigh 2, others 1.
ModelGraph InitialMaps(const Collection& c, double wrong, int heavy, uint64_t seed) {
  const int n = static_cast<int>(c.shapes.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ModelGraph graph(n);
  auto add = [&](int i, int j) {
    InitialMap map;
    map.source = i;
    map.target = j;
    map.weight = i == heavy ? 2.0 : 1.0;
    const int mj = c.shapes[j].num_samples();
    for (int p = 0; p < c.shapes[i].num_samples(); ++p) {
      map.map.push_back(unit(rng) < wrong ? static_cast<int>(rng() % mj)
                                          : test::MapPoint(c, i, p, j));
    }
    EXPECT_TRUE(graph.AddMap(map, Counts(c)).ok());
  };
  for (int i = 0; i < n; ++i) {
    add(i, (i + 1) % n);
    add((i + 1) % n, i);
    add(i, (i + 2) % n);
  }
  return graph;
}

ConsistentMapsOptions SmallOptions() {
  ConsistentMapsOptions options;
  options.max_bases = 3;
  return options;
}

// Share of samples (over all ordered pairs) that phi_ij maps to the true image.
double Accuracy(const Collection& c, const Network& network) {
  const int n = static_cast<int>(c.shapes.size());
  int right = 0, total = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const absl::StatusOr<PointMap> phi = network.MapSamples(i, j);
      EXPECT_TRUE(phi.ok());
      for (int p = 0; p < c.shapes[i].num_samples(); ++p) {
        right += (*phi)[p] == c.TrueImage(i, p, j);
        ++total;
      }
    }
  }
  return static_cast<double>(right) / total;
}

TEST(BaseSelectionTest, FirstBaseHasTheLargestOutgoingWeight) {
  const Collection c = MakeCollection(5, 8, 0.0, 1);
  EXPECT_EQ(FirstBaseShape(InitialMaps(c, 0.0, 3, 1)), 3);
  // Every shape has 3 maps of weight 1 leaving it (no heavy shape): the smaller index
  // wins.
  EXPECT_EQ(FirstBaseShape(InitialMaps(c, 0.0, -1, 1)), 0);
  // Summed, not maximal: two maps of 1 beat one of 1.5.
  ModelGraph graph(3);
  const std::vector<int> counts = {8, 8, 8};
  PointMap identity(8);
  for (int s = 0; s < 8; ++s) identity[s] = s;
  ASSERT_TRUE(
      graph.AddMap({.source = 0, .target = 1, .weight = 1.5, .map = identity}, counts)
          .ok());
  ASSERT_TRUE(
      graph.AddMap({.source = 2, .target = 0, .weight = 1.0, .map = identity}, counts)
          .ok());
  ASSERT_TRUE(
      graph.AddMap({.source = 2, .target = 1, .weight = 1.0, .map = identity}, counts)
          .ok());
  EXPECT_EQ(FirstBaseShape(graph), 2);
}

TEST(BaseSelectionTest, NextBaseIsTheShapeTheBasesReachWorst) {
  // weights[k][i] = w_{b_k, i} (bases 0 and 1). Over the bases, shape 2 is reached at
  // most 0.3, shape 3 at most 0.6, shape 4 at most 0.2: 4 is next, then 2. Bases
  // themselves never are, whatever their weights (w_00 = 0).
  const std::vector<std::vector<double>> weights = {{0.0, 0.9, 0.1, 0.6, 0.2},
                                                    {0.5, 0.0, 0.3, 0.4, 0.1}};
  EXPECT_EQ(NextBaseShape({0, 1}, weights), 4);
  EXPECT_EQ(NextBaseShape({0, 1, 4}, weights), 2);
  // Ties go to the smaller index (shapes 2 and 3 both at 0.3).
  EXPECT_EQ(NextBaseShape({0}, {{0.0, 0.9, 0.3, 0.3}}), 2);
  EXPECT_EQ(NextBaseShape({0, 1, 2, 3}, {{0.0, 0.9, 0.3, 0.3}}), -1);
  EXPECT_EQ(NextBaseShape({}, {}), -1);
}

TEST(ConsistentMapsTest, AddsBasesInTheOrderOfSec23AndReturnsTheKeptNetwork) {
  const Collection c = MakeCollection(6, 40, 0.01, 7);
  const ModelGraph initial = InitialMaps(c, 0.15, 4, 8);
  ConsistentMapsOptions options = SmallOptions();
  options.stop_relative_change = 0.0;  // never "stable": only max_bases or "worse"
  NullProgress progress;
  ConsistentMapsSummary summary;
  const absl::StatusOr<ConsistentMaps> result = ComputeConsistentMaps(
      initial, c.shapes, CollectionSigma(c.shapes), options, progress, &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_GE(summary.iterations.size(), 1u);
  ASSERT_LE(summary.iterations.size(), 3u);
  for (const BaseIteration& it : summary.iterations) {
    std::cout << "base " << it.base << ": " << it.quality.BriefReport() << "\n";
  }
  std::cout << summary.stop_reason << "\n";
  EXPECT_EQ(summary.iterations[0].base, 4);
  std::vector<int> tried = {summary.iterations[0].base};
  std::vector<std::vector<double>> weights = {summary.iterations[0].diffusion.weights};
  for (size_t k = 1; k < summary.iterations.size(); ++k) {
    EXPECT_EQ(summary.iterations[k].base, NextBaseShape(tried, weights)) << k;
    tried.push_back(summary.iterations[k].base);
    weights.push_back(summary.iterations[k].diffusion.weights);
  }
  // The result is the network of the kept iterations, with their bases and quality.
  ASSERT_GE(summary.kept_iterations, 1);
  const int kept = summary.kept_iterations;
  EXPECT_EQ(result->bases, std::vector<int>(tried.begin(), tried.begin() + kept));
  ASSERT_EQ(result->base_maps.size(), static_cast<size_t>(kept));
  for (int k = 0; k < kept; ++k) EXPECT_EQ(result->base_maps[k].base, tried[k]);
  EXPECT_EQ(result->network.base_shapes(), result->bases);
  EXPECT_EQ(result->quality.neighbor.mean,
            summary.iterations[kept - 1].quality.neighbor.mean);
  EXPECT_EQ(result->quality.cycle.mean, summary.iterations[kept - 1].quality.cycle.mean);
  const int tried_count = static_cast<int>(summary.iterations.size());
  if (summary.stop_reason == "reached max_bases") {
    EXPECT_EQ(tried_count, 3);
    EXPECT_EQ(kept, 3);
  } else if (absl::StrContains(summary.stop_reason, "worse")) {
    EXPECT_EQ(tried_count, kept + 1);
  } else {
    // With a tolerance of 0, "stable" means both means exactly unchanged.
    EXPECT_EQ(summary.stop_reason, "quality changed by less than 0%");
    EXPECT_EQ(tried_count, kept);
    EXPECT_EQ(summary.iterations[kept - 1].quality.neighbor.mean,
              summary.iterations[kept - 2].quality.neighbor.mean);
  }
  // 15% of the initial images are wrong; the consistent maps repair most of them.
  EXPECT_GT(Accuracy(c, result->network), 0.95);
}

// Sparse keypoint maps (issue 13): every ordered pair maps only the samples of the same
// 12 cloud points (of 40), a third of them to random keypoints, and map 1 -> 2 is wrong
// as a whole. The sparse step (on by default) gives consistent maps right almost
// everywhere; without it most samples are never reached.
TEST(ConsistentMapsTest, SparseNoisyKeypointMapsAreCleanedAndSpread) {
  const Collection c = MakeCollection(6, 40, 0.002, 13);
  std::mt19937_64 rng(13);
  ModelGraph initial(6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (i == j) continue;
      InitialMap map{i, j, 1.0, PointMap(40, kUnmapped)};
      for (int p = 0; p < 12; ++p) {
        const bool wrong = (i == 1 && j == 2) || rng() % 3 == 0;
        map.map[c.inverse[i][p]] = c.inverse[j][wrong ? rng() % 12 : p];
      }
      ASSERT_TRUE(initial.AddMap(map, Counts(c)).ok());
    }
  }
  NullProgress progress;
  ConsistentMapsSummary summary;
  const double sigma = CollectionSigma(c.shapes);
  absl::StatusOr<ConsistentMaps> result =
      ComputeConsistentMaps(initial, c.shapes, sigma, SmallOptions(), progress, &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_TRUE(summary.sparse.applied);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("sparse initial maps"));
  const double with_step = Accuracy(c, result->network);
  EXPECT_GT(with_step, 0.9);

  ConsistentMapsOptions off = SmallOptions();
  off.sparse.mode = SparseMapsMode::kOff;
  result = ComputeConsistentMaps(initial, c.shapes, sigma, off, progress, &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_FALSE(summary.sparse.applied);
  EXPECT_LT(Accuracy(c, result->network), with_step - 0.3);
}

TEST(ConsistentMapsTest, StopsAtMaxBasesOrWhenTheQualityIsStable) {
  const Collection c = MakeCollection(5, 30, 0.01, 9);
  const ModelGraph initial = InitialMaps(c, 0.1, 2, 10);
  NullProgress progress;
  ConsistentMapsOptions one = SmallOptions();
  one.max_bases = 1;
  ConsistentMapsSummary summary;
  absl::StatusOr<ConsistentMaps> result = ComputeConsistentMaps(
      initial, c.shapes, CollectionSigma(c.shapes), one, progress, &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_THAT(result->bases, ElementsAre(2));
  EXPECT_EQ(summary.iterations.size(), 1u);
  EXPECT_EQ(summary.stop_reason, "reached max_bases");
  // Every change counts as stable: the second base ends the loop (kept, or dropped as
  // worse), whatever max_bases allows.
  ConsistentMapsOptions lax = SmallOptions();
  lax.max_bases = 5;
  lax.stop_relative_change = 1e9;
  summary = {};
  result = ComputeConsistentMaps(initial, c.shapes, CollectionSigma(c.shapes), lax,
                                 progress, &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(summary.iterations.size(), 2u);
  if (summary.kept_iterations == 2) {
    EXPECT_THAT(summary.stop_reason, HasSubstr("quality changed by less than"));
  } else {
    EXPECT_THAT(summary.stop_reason, HasSubstr("worse"));
  }
}

class CancelAtOnce final : public ProgressSink {
 public:
  void BeginStage(std::string_view, int) override {}
  void Advance(int) override {}
  void Note(std::string_view) override {}
  bool Cancelled() const override { return true; }
};

TEST(ConsistentMapsTest, RefusesWhatItCannotUse) {
  const Collection c = MakeCollection(4, 12, 0.01, 11);
  NullProgress progress;
  const double sigma = CollectionSigma(c.shapes);
  // A graph without a path to shape 3.
  ModelGraph disconnected(4);
  PointMap identity(12);
  for (int s = 0; s < 12; ++s) identity[s] = test::MapPoint(c, 0, s, 1);
  ASSERT_TRUE(
      disconnected.AddMap({.source = 0, .target = 1, .map = identity}, Counts(c)).ok());
  EXPECT_EQ(ComputeConsistentMaps(disconnected, c.shapes, sigma, SmallOptions(), progress,
                                  nullptr)
                .status()
                .code(),
            absl::StatusCode::kFailedPrecondition);
  const ModelGraph initial = InitialMaps(c, 0.0, 0, 12);
  EXPECT_EQ(ComputeConsistentMaps(initial, std::span(c.shapes).first(3), sigma,
                                  SmallOptions(), progress, nullptr)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  ConsistentMapsOptions bad = SmallOptions();
  bad.max_bases = 0;
  EXPECT_FALSE(
      ComputeConsistentMaps(initial, c.shapes, sigma, bad, progress, nullptr).ok());
  CancelAtOnce cancel;
  EXPECT_EQ(
      ComputeConsistentMaps(initial, c.shapes, sigma, SmallOptions(), cancel, nullptr)
          .status()
          .code(),
      absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace cmaps
