// PrepareSparseInitialMaps: sparse, noisy keypoint maps with a wrong whole map become
// complete maps that are right almost everywhere; dense maps pass unchanged.
#include "cmaps/sync/sparse_initial_maps.h"

#include <random>

#include "gtest/gtest.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

std::vector<int> Samples(const test::Collection& c) {
  std::vector<int> samples;
  for (const Shape& s : c.shapes) samples.push_back(s.num_samples());
  return samples;
}

// Every ordered pair mapped on the samples of the first `keypoints` cloud points, a
// fraction `random` of the rows sent to a random sample, map 1 -> 2 a random one.
ModelGraph SparseGraph(const test::Collection& c, int keypoints, double random,
                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int n = static_cast<int>(c.shapes.size());
  const std::vector<int> samples = Samples(c);
  ModelGraph graph(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      InitialMap map{i, j, 1.0, PointMap(samples[i], kUnmapped)};
      for (int p = 0; p < keypoints; ++p) {
        const bool wrong = (i == 1 && j == 2) ||
                           std::uniform_real_distribution<double>(0, 1)(rng) < random;
        map.map[c.inverse[i][p]] =
            wrong ? c.inverse[j][rng() % keypoints] : c.inverse[j][p];
      }
      EXPECT_TRUE(graph.AddMap(std::move(map), samples).ok());
    }
  }
  return graph;
}

double Correct(const test::Collection& c, const ModelGraph& graph) {
  int right = 0, total = 0;
  for (const InitialMap& map : graph.maps()) {
    for (size_t s = 0; s < map.map.size(); ++s) {
      ++total;
      right += map.map[s] == c.TrueImage(map.source, static_cast<int>(s), map.target);
    }
  }
  return static_cast<double>(right) / total;
}

TEST(SparseInitialMapsTest, SparseNoisyMapsBecomeCompleteAndRight) {
  const test::Collection c = test::MakeCollection(8, 60, 0.002, 6);
  const ModelGraph graph = SparseGraph(c, 20, 0.3, 6);
  const double before = Correct(c, graph);  // at most 1/3: 20 of 60 rows mapped
  SparseMapsSummary summary;
  absl::StatusOr<ModelGraph> prepared =
      PrepareSparseInitialMaps(graph, c.shapes, 0.03, SparseMapsOptions(), &summary);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_TRUE(summary.applied);
  EXPECT_NEAR(summary.median_coverage, 20.0 / 60.0, 1e-12);
  ASSERT_EQ(prepared->maps().size(), graph.maps().size());
  for (const InitialMap& map : prepared->maps()) {
    EXPECT_EQ(std::count(map.map.begin(), map.map.end(), kUnmapped), 0);
  }
  EXPECT_GT(Correct(c, *prepared), 0.9)
      << "before " << before << "; " << summary.BriefReport();
}

// The maps of `graph` between shapes at most 2 apart on a ring of the shapes (a sparse
// graph of valence 4, i -> i +- 1, i +- 2 mod n).
ModelGraph Band(const ModelGraph& graph, const test::Collection& c) {
  const int n = graph.num_shapes();
  ModelGraph band(n);
  for (const InitialMap& map : graph.maps()) {
    const int step = (map.target - map.source + n) % n;
    if (std::min(step, n - step) <= 2) {
      EXPECT_TRUE(band.AddMap(map, Samples(c)).ok());
    }
  }
  return band;
}

// In a collection of up to complete_graph_max_shapes shapes the pairs the user did not
// give are read back from the synchronisation too: from 4n maps, all n (n - 1), right
// almost everywhere (judged against the collection's ground truth). Above it, or
// without the synchronisation, only the given pairs.
TEST(SparseInitialMapsTest, SmallCollectionsGetEveryPairFromTheSynchronisation) {
  const test::Collection c = test::MakeCollection(8, 60, 0.002, 6);
  const ModelGraph band = Band(SparseGraph(c, 20, 0.2, 6), c);
  ASSERT_EQ(band.maps().size(), 32u);
  SparseMapsOptions options;
  options.complete_graph_max_shapes = 8;
  SparseMapsSummary summary;
  absl::StatusOr<ModelGraph> prepared =
      PrepareSparseInitialMaps(band, c.shapes, 0.03, options, &summary);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  ASSERT_EQ(prepared->maps().size(), 8u * 7u) << summary.BriefReport();
  for (const InitialMap& given : band.maps()) {
    const InitialMap* kept = prepared->Find(given.source, given.target);
    ASSERT_NE(kept, nullptr);
    EXPECT_EQ(kept->weight, given.weight);
  }
  ModelGraph added(8);
  for (const InitialMap& map : prepared->maps()) {
    EXPECT_EQ(std::count(map.map.begin(), map.map.end(), kUnmapped), 0);
    if (band.Find(map.source, map.target) == nullptr) {
      EXPECT_EQ(map.weight, 1.0);  // the median of the given weights
      ASSERT_TRUE(added.AddMap(map, Samples(c)).ok());
    }
  }
  EXPECT_GT(Correct(c, added), 0.9) << summary.BriefReport();

  options.complete_graph_max_shapes = 7;
  prepared = PrepareSparseInitialMaps(band, c.shapes, 0.03, options);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->maps().size(), band.maps().size());
  options.complete_graph_max_shapes = 8;
  options.synchronize = false;  // nothing to read the other pairs from
  prepared = PrepareSparseInitialMaps(band, c.shapes, 0.03, options);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->maps().size(), band.maps().size());
}

TEST(SparseInitialMapsTest, DenseMapsAndModeOffPassUnchanged) {
  const test::Collection c = test::MakeCollection(4, 30, 0.0, 7);
  const ModelGraph sparse = SparseGraph(c, 10, 0.3, 7);
  SparseMapsOptions off;
  off.mode = SparseMapsMode::kOff;
  SparseMapsSummary summary;
  absl::StatusOr<ModelGraph> out =
      PrepareSparseInitialMaps(sparse, c.shapes, 0.05, off, &summary);
  ASSERT_TRUE(out.ok());
  EXPECT_FALSE(summary.applied);
  for (size_t m = 0; m < sparse.maps().size(); ++m) {
    EXPECT_EQ(out->maps()[m].map, sparse.maps()[m].map);
  }
  const ModelGraph dense = SparseGraph(c, 30, 0.3, 8);  // every sample mapped
  out = PrepareSparseInitialMaps(dense, c.shapes, 0.05, SparseMapsOptions(), &summary);
  ASSERT_TRUE(out.ok());
  EXPECT_FALSE(summary.applied);
  EXPECT_EQ(summary.median_coverage, 1.0);
  for (size_t m = 0; m < dense.maps().size(); ++m) {
    EXPECT_EQ(out->maps()[m].map, dense.maps()[m].map);
  }
  SparseMapsOptions on;
  on.mode = SparseMapsMode::kOn;
  out = PrepareSparseInitialMaps(dense, c.shapes, 0.05, on, &summary);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_TRUE(summary.applied);
}

TEST(SparseInitialMapsTest, Refusals) {
  const test::Collection c = test::MakeCollection(3, 10, 0.0, 9);
  const ModelGraph graph = SparseGraph(c, 4, 0.0, 9);
  SparseMapsOptions options;
  options.min_weight = 1.0;
  EXPECT_FALSE(PrepareSparseInitialMaps(graph, c.shapes, 0.05, options).ok());
  EXPECT_FALSE(PrepareSparseInitialMaps(graph, std::span<const Shape>(c.shapes).first(2),
                                        0.05, SparseMapsOptions())
                   .ok());
  EXPECT_FALSE(PrepareSparseInitialMaps(graph, c.shapes, 0.0, SparseMapsOptions()).ok());
}

}  // namespace
}  // namespace cmaps
