// Model-graph construction: pair selection (all pairs, kNN + MST connected by
// construction, checked by an independent breadth-first search) and the whole stage
// on three small shapes with known correspondences.
#include "cmaps/initial/initial_maps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <queue>
#include <random>
#include <set>
#include <string>

#include "testing/initial_shapes.h"
#include "testing/small_spectra.h"

namespace cmaps {
namespace {

using test::MakeShape;
using test::MovedCopy;
using test::SymmetricBlob;

bool ConnectedByBfs(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::vector<int>> adjacent(n);
  for (const auto& [a, b] : pairs) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<uint8_t> seen(n, 0);
  std::queue<int> queue;
  queue.push(0);
  seen[0] = 1;
  int count = 1;
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop();
    for (int v : adjacent[u]) {
      if (!seen[v]) {
        seen[v] = 1;
        ++count;
        queue.push(v);
      }
    }
  }
  return count == n;
}

TEST(InitialMapsTest, DefaultsValidate) {
  EXPECT_TRUE(InitialMapOptions().Validate().ok());
  InitialMapOptions bad;
  bad.num_threads = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(InitialMapsTest, SmallCollectionsGetAllOrderedPairs) {
  std::vector<Eigen::VectorXd> descriptors(5, Eigen::VectorXd::Ones(3));
  const auto pairs = SelectPairs(descriptors, InitialMapOptions());
  EXPECT_EQ(pairs.size(), 20u);
  const std::set<std::pair<int, int>> unique(pairs.begin(), pairs.end());
  EXPECT_EQ(unique.size(), 20u);
  for (const auto& [a, b] : pairs) EXPECT_NE(a, b);
}

// Shape descriptors of three far-apart clusters of 12 shapes (shape i in cluster i / 12).
std::vector<Eigen::VectorXd> ThreeClusters() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.0, 0.01);
  std::vector<Eigen::VectorXd> descriptors;
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 12; ++i) {
      Eigen::VectorXd d(4);
      for (int k = 0; k < 4; ++k) d[k] = (k + 1) * (1.0 + 5.0 * c) + jitter(rng);
      descriptors.push_back(d);
    }
  }
  return descriptors;
}

// What every sparse model graph must be: connected, no pair twice, no shape paired with
// itself, each map in both directions.
void ExpectConnectedSymmetricPairs(int n, const std::vector<std::pair<int, int>>& pairs) {
  EXPECT_TRUE(ConnectedByBfs(n, pairs));
  const std::set<std::pair<int, int>> unique(pairs.begin(), pairs.end());
  EXPECT_EQ(unique.size(), pairs.size());
  for (const auto& [a, b] : pairs) {
    EXPECT_NE(a, b);
    EXPECT_TRUE(unique.count({b, a})) << a << " " << b;
  }
}

// Pairs whose two shapes lie in different clusters of ThreeClusters().
int CrossClusterPairs(const std::vector<std::pair<int, int>>& pairs) {
  int cross = 0;
  for (const auto& [a, b] : pairs) cross += a / 12 != b / 12;
  return cross;
}

TEST(InitialMapsTest, KnnGraphOfSeparatedClustersIsConnected) {
  // 2 nearest neighbours stay inside a cluster, so only the spanning-tree edges can
  // connect them.
  const std::vector<Eigen::VectorXd> descriptors = ThreeClusters();
  InitialMapOptions options;
  options.num_neighbors = 2;
  options.num_random_neighbors = 0;
  const auto pairs = SelectPairs(descriptors, options);
  ExpectConnectedSymmetricPairs(36, pairs);
  // two tree edges between clusters, in both directions
  EXPECT_EQ(CrossClusterPairs(pairs), 4);
  EXPECT_LT(pairs.size(), 36u * 35u / 4);  // sparse
}

TEST(InitialMapsTest, RandomPartnersLinkSeparatedClusters) {
  // 2 nearest neighbours and 3 random partners per shape: the partners are drawn from
  // the whole collection, so about 2/3 of them cross clusters.
  const std::vector<Eigen::VectorXd> descriptors = ThreeClusters();
  InitialMapOptions options;
  options.num_neighbors = 2;
  options.num_random_neighbors = 3;
  const auto pairs = SelectPairs(descriptors, options);
  EXPECT_EQ(pairs, SelectPairs(descriptors, options));  // seeded: the same every time
  ExpectConnectedSymmetricPairs(36, pairs);
  std::vector<int> degree(36, 0);
  for (const auto& [a, b] : pairs) ++degree[a];
  // Each shape drew 3 partners it did not have yet, besides its 2 nearest.
  for (int i = 0; i < 36; ++i) EXPECT_GE(degree[i], 5) << i;
  // 108 draws, 2/3 of them across clusters in expectation (72); far more than the
  // 2 tree edges the graph has without them.
  EXPECT_GT(CrossClusterPairs(pairs) / 2, 40);
  EXPECT_LE(pairs.size(), 2u * (36 * 2 + 36 * 3 + 35));
}

TEST(InitialMapsTest, RandomPartnersStopAtTheCompleteGraph) {
  std::vector<Eigen::VectorXd> descriptors;
  for (int i = 0; i < 30; ++i)
    descriptors.push_back(Eigen::VectorXd::Constant(3, i + 1.0));
  InitialMapOptions options;
  options.num_random_neighbors = 1000;
  EXPECT_EQ(SelectPairs(descriptors, options).size(), 30u * 29u);
}

class RecordingProgress : public ProgressSink {
 public:
  void BeginStage(std::string_view stage, int total) override {
    std::lock_guard<std::mutex> lock(mutex_);
    stages.emplace_back(stage);
    totals.push_back(total);
  }
  void Advance(int done) override {
    std::lock_guard<std::mutex> lock(mutex_);
    last_done = std::max(last_done, done);
  }
  void Note(std::string_view message) override {}
  std::vector<std::string> stages;
  std::vector<int> totals;
  int last_done = 0;

 private:
  std::mutex mutex_;
};

// Three moved copies of the blob with known correspondences; `extremities` switches
// InitialMapOptions::match_extremities (its candidates, then the choice by cycles).
void ExpectThreeShapesMatched(bool extremities) {
  const TriangleMesh blob = SymmetricBlob(4);
  std::vector<int> perm1, perm2;
  std::vector<Shape> shapes;
  shapes.push_back(MakeShape(blob, 80));
  shapes.push_back(MakeShape(MovedCopy(blob, false, 3.0, &perm1, 1), 80, 11));
  shapes.push_back(MakeShape(MovedCopy(blob, false, 0.5, &perm2, 2), 80, 29));
  InitialMapOptions options;
  options.spectrum = test::SmallSpectrum();
  options.matcher = test::SmallMatcher();
  options.match_extremities = extremities;
  RecordingProgress progress;
  InitialMapSummary summary;
  auto graph = ComputeInitialMaps(shapes, options, &progress, &summary);
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->maps().size(), 6u);
  EXPECT_TRUE(graph->IsConnected());
  EXPECT_EQ(summary.num_maps, 6);
  EXPECT_TRUE(summary.all_pairs);
  ASSERT_EQ(progress.stages.size(), 2u);
  EXPECT_EQ(progress.totals[1], 6);
  EXPECT_EQ(progress.last_done, 6);
  // Every map: sample s must land in the cell of the image of its vertex.
  const std::vector<const std::vector<int>*> perm = {nullptr, &perm1, &perm2};
  const auto true_vertex = [&](int shape, int v) {
    return shape == 0 ? v : (*perm[shape])[v];
  };
  for (const InitialMap& m : graph->maps()) {
    int correct = 0;
    for (int s = 0; s < shapes[m.source].num_samples(); ++s) {
      // The blob's vertex behind the source sample, then its copy in the target.
      const int sample_vertex = shapes[m.source].samples[s];
      int v = sample_vertex;
      if (m.source != 0) {
        v = static_cast<int>(
            std::find(perm[m.source]->begin(), perm[m.source]->end(), sample_vertex) -
            perm[m.source]->begin());
      }
      correct += m.map[s] == shapes[m.target].vertex_to_sample[true_vertex(m.target, v)];
    }
    EXPECT_GE(correct, 76) << m.source << " -> " << m.target;  // 95%: cell borders
    EXPECT_GT(m.weight, 0.0);
  }
}

TEST(InitialMapsTest, ThreeShapesEndToEnd) { ExpectThreeShapesMatched(false); }

TEST(InitialMapsTest, ThreeShapesEndToEndByExtremities) {
  ExpectThreeShapesMatched(true);
}

TEST(InitialMapsTest, RejectsTooFewShapes) {
  std::vector<Shape> one(1);
  EXPECT_EQ(ComputeInitialMaps(one, InitialMapOptions()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cmaps
