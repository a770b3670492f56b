// PruneInconsistentMaps on hand-built graphs of four-point line shapes (unit spacing):
// a reversed map among identities is left out, unless it is the only way from its
// source to its target.
#include "cmaps/sync/cycle_pruning.h"

#include <gtest/gtest.h>

#include <vector>

#include "testing/joint_instances.h"

namespace cmaps {
namespace {

using test::LineShapes;

// The maps `pairs`, identities except 0 -> 1, which reverses the line.
ModelGraph Graph(int n, const std::vector<std::pair<int, int>>& pairs) {
  ModelGraph graph(n);
  const std::vector<int> samples(n, 4);
  for (const auto& [i, j] : pairs) {
    const PointMap map = i == 0 && j == 1 ? PointMap{3, 2, 1, 0} : PointMap{0, 1, 2, 3};
    EXPECT_TRUE(graph.AddMap({i, j, 1.0, map}, samples).ok());
  }
  return graph;
}

TEST(CyclePruningTest, LeavesOutTheMapThatItsCyclesContradict) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != j) pairs.emplace_back(i, j);
    }
  }
  const ModelGraph graph = Graph(4, pairs);
  // A complete graph is left as it is by default: the network outvotes the flip.
  EXPECT_EQ(PruneInconsistentMaps(graph, LineShapes(4), 0.1, {})->maps().size(), 12u);
  CyclePruningOptions options;
  options.sparse_graphs_only = false;
  CyclePruningSummary summary;
  const absl::StatusOr<ModelGraph> pruned =
      PruneInconsistentMaps(graph, LineShapes(4), 0.1, options, &summary);
  ASSERT_TRUE(pruned.ok()) << pruned.status();
  EXPECT_EQ(pruned->maps().size(), 11u);
  EXPECT_EQ(pruned->Find(0, 1), nullptr);
  EXPECT_NE(pruned->Find(1, 0), nullptr);
  EXPECT_EQ(summary.left_out, 1);
  EXPECT_EQ(summary.candidates, 1);
  // Off, or a bound above the flip's score (2 units = 20 sigma): nothing goes.
  CyclePruningOptions off = options;
  off.enabled = false;
  EXPECT_EQ(PruneInconsistentMaps(graph, LineShapes(4), 0.1, off)->maps().size(), 12u);
  CyclePruningOptions high = options;
  high.min_score_sigma = 25.0;
  EXPECT_EQ(PruneInconsistentMaps(graph, LineShapes(4), 0.1, high)->maps().size(), 12u);
}

TEST(CyclePruningTest, KeepsAMapThatIsTheOnlyPathToItsTarget) {
  // Shape 0 is joined to the others by 0 -> 1 and 1 -> 0 only; 1, 2, 3 by every pair.
  const ModelGraph graph =
      Graph(4, {{0, 1}, {1, 0}, {1, 2}, {2, 1}, {1, 3}, {3, 1}, {2, 3}, {3, 2}});
  CyclePruningSummary summary;
  const absl::StatusOr<ModelGraph> pruned =
      PruneInconsistentMaps(graph, LineShapes(4), 0.1, {}, &summary);
  ASSERT_TRUE(pruned.ok()) << pruned.status();
  EXPECT_EQ(pruned->maps().size(), 8u);
  EXPECT_EQ(summary.candidates, 2);  // both maps of the 2-cycle 0 -> 1 -> 0
  EXPECT_EQ(summary.left_out, 0);
}

TEST(CyclePruningTest, RefusesBadBounds) {
  CyclePruningOptions bad;
  bad.relative_score = 0.5;
  EXPECT_EQ(PruneInconsistentMaps(ModelGraph(2), LineShapes(2), 0.1, bad).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cmaps
