// SynchronizePartialMaps on collections with known maps: exact partial maps come back
// unchanged, and random rows and a wrong whole map are outvoted by the other maps.
#include "cmaps/sync/permutation_synchronization.h"

#include <random>

#include "gtest/gtest.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

// Every ordered pair of `c` mapped on the samples holding the first `keypoints` cloud
// points, a fraction `random` of the rows sent to another keypoint, and the map 1 -> 2
// replaced by a random bijection of the keypoints when `wrong_map`.
ModelGraph KeypointGraph(const test::Collection& c, int keypoints, double random,
                         bool wrong_map, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int n = static_cast<int>(c.shapes.size());
  std::vector<int> samples;
  for (const Shape& s : c.shapes) samples.push_back(s.num_samples());
  ModelGraph graph(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      InitialMap map{i, j, 1.0, PointMap(samples[i], kUnmapped)};
      std::vector<int> shuffled(keypoints);
      std::iota(shuffled.begin(), shuffled.end(), 0);
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      for (int p = 0; p < keypoints; ++p) {
        int cloud = p;
        if (wrong_map && i == 1 && j == 2) {
          cloud = shuffled[p];
        } else if (std::uniform_real_distribution<double>(0, 1)(rng) < random) {
          cloud = (p + 1 + static_cast<int>(rng() % (keypoints - 1))) % keypoints;
        }
        map.map[c.inverse[i][p]] = c.inverse[j][cloud];
      }
      EXPECT_TRUE(graph.AddMap(std::move(map), samples).ok());
    }
  }
  return graph;
}

// Share of the keypoint rows of `maps` that are right.
double Correct(const test::Collection& c, const std::vector<SynchronizedMap>& maps,
               int keypoints) {
  int right = 0, total = 0;
  for (const SynchronizedMap& map : maps) {
    for (int p = 0; p < keypoints; ++p) {
      ++total;
      right += map.image[c.inverse[map.source][p]] == c.inverse[map.target][p];
    }
  }
  return static_cast<double>(right) / total;
}

std::vector<int> Samples(const test::Collection& c) {
  std::vector<int> samples;
  for (const Shape& s : c.shapes) samples.push_back(s.num_samples());
  return samples;
}

TEST(PermutationSynchronizationTest, ExactPartialMapsComeBackUnchanged) {
  const test::Collection c = test::MakeCollection(5, 40, 0.0, 1);
  const ModelGraph graph = KeypointGraph(c, 15, 0.0, false, 1);
  PermutationSyncSummary summary;
  absl::StatusOr<std::vector<SynchronizedMap>> out = SynchronizePartialMaps(
      graph, Samples(c), std::vector<std::vector<double>>(graph.maps().size()), {},
      &summary);
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->size(), graph.maps().size());
  for (size_t m = 0; m < out->size(); ++m)
    EXPECT_EQ((*out)[m].image, graph.maps()[m].map);
  EXPECT_EQ(summary.universe_size, 15);
  EXPECT_EQ(summary.active_samples, 5 * 15);
  EXPECT_EQ(summary.changed_rows, 0);
  EXPECT_EQ(summary.output_rows, summary.input_rows);
}

TEST(PermutationSynchronizationTest, OutvotesRandomRowsAndAWrongMap) {
  const test::Collection c = test::MakeCollection(10, 50, 0.0, 2);
  const int keypoints = 20;
  const ModelGraph graph = KeypointGraph(c, keypoints, 0.25, true, 2);
  std::vector<SynchronizedMap> input;
  for (const InitialMap& map : graph.maps()) {
    input.push_back({map.source, map.target, map.map, {}});
  }
  const double before = Correct(c, input, keypoints);
  ASSERT_LT(before, 0.8);
  absl::StatusOr<std::vector<SynchronizedMap>> out = SynchronizePartialMaps(
      graph, Samples(c), std::vector<std::vector<double>>(graph.maps().size()), {});
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_GT(Correct(c, *out, keypoints), 0.97) << "input " << before;
  // The wrong map 1 -> 2 itself is repaired.
  for (const SynchronizedMap& map : *out) {
    if (map.source != 1 || map.target != 2) continue;
    int right = 0;
    for (int p = 0; p < keypoints; ++p) {
      right += map.image[c.inverse[1][p]] == c.inverse[2][p];
    }
    EXPECT_GE(right, 18);
  }
}

// Zero weights remove correspondences: maps whose wrong rows weigh 0 are as good as
// maps without them (each keypoint stays connected to its copies through the others).
TEST(PermutationSynchronizationTest, WeightsSilenceRows) {
  const test::Collection c = test::MakeCollection(6, 30, 0.0, 3);
  const ModelGraph graph = KeypointGraph(c, 12, 0.4, false, 3);
  std::vector<std::vector<double>> weights;
  for (const InitialMap& map : graph.maps()) {
    std::vector<double> w(map.map.size(), 0.0);
    for (int p = 0; p < 12; ++p) {
      const int s = c.inverse[map.source][p];
      w[s] = map.map[s] == c.inverse[map.target][p] ? 1.0 : 0.0;
    }
    weights.push_back(w);
  }
  PermutationSyncOptions options;
  options.universe_size = 12;
  absl::StatusOr<std::vector<SynchronizedMap>> out =
      SynchronizePartialMaps(graph, Samples(c), weights, options);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(Correct(c, *out, 12), 1.0);
}

TEST(PermutationSynchronizationTest, Refusals) {
  const test::Collection c = test::MakeCollection(3, 10, 0.0, 4);
  const ModelGraph graph = KeypointGraph(c, 5, 0.0, false, 4);
  const std::vector<std::vector<double>> none(graph.maps().size());
  EXPECT_FALSE(SynchronizePartialMaps(graph, {10, 10}, none, {}).ok());
  EXPECT_FALSE(SynchronizePartialMaps(graph, Samples(c), {}, {}).ok());
  std::vector<std::vector<double>> short_weights = none;
  short_weights[0] = {1.0};
  EXPECT_FALSE(SynchronizePartialMaps(graph, Samples(c), short_weights, {}).ok());
  PermutationSyncOptions options;
  options.min_cosine = 1.5;
  EXPECT_FALSE(SynchronizePartialMaps(graph, Samples(c), none, options).ok());
  EXPECT_EQ(SynchronizePartialMaps(ModelGraph(3), Samples(c), {}, {}).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace cmaps
