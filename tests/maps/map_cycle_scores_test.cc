// MapCycleScores against a hand-checked case and a brute force over every 2- and
// 3-cycle: four shapes of four points on a line (unit spacing), identity maps between
// all of them except 0 -> 1, which reverses the line (s -> 3 - s, a "flip").
#include "cmaps/maps/map_cycle_scores.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "testing/joint_instances.h"

namespace cmaps {
namespace {

using test::LineShapes;

// Every ordered pair; 0 -> 1 reversed, 2 -> 3 with its last row unmapped.
ModelGraph FlippedGraph() {
  ModelGraph graph(4);
  const std::vector<int> samples(4, 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i == j) continue;
      PointMap map = {0, 1, 2, 3};
      if (i == 0 && j == 1) map = {3, 2, 1, 0};
      if (i == 2 && j == 3) map[3] = kUnmapped;
      EXPECT_TRUE(graph.AddMap({i, j, 1.0, map}, samples).ok());
    }
  }
  return graph;
}

// Mean return distance of the cycle of maps `path` (shape ids, first = last), by
// composing the maps one sample at a time.
double Return(const ModelGraph& graph, const Shape& shape, const std::vector<int>& path) {
  double total = 0.0;
  int count = 0;
  for (int s = 0; s < 4; ++s) {
    int x = s;
    for (size_t e = 0; e + 1 < path.size() && x != kUnmapped; ++e) {
      x = graph.Find(path[e], path[e + 1])->map[x];
    }
    if (x == kUnmapped) continue;
    total += shape.distances(s, x);
    ++count;
  }
  return total / count;
}

TEST(MapCycleScoresTest, MatchesABruteForceOverEveryShortCycle) {
  const std::vector<Shape> shapes = LineShapes(4);
  const ModelGraph graph = FlippedGraph();
  const std::vector<MapCycleScore> scores = MapCycleScores(graph, shapes);
  ASSERT_EQ(scores.size(), graph.maps().size());
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    const int i = graph.maps()[m].source, j = graph.maps()[m].target;
    std::vector<double> returns = {Return(graph, shapes[i], {i, j, i})};
    for (int k = 0; k < 4; ++k) {
      if (k != i && k != j) returns.push_back(Return(graph, shapes[i], {i, j, k, i}));
    }
    std::sort(returns.begin(), returns.end());
    EXPECT_EQ(scores[m].cycles, 3) << i << " -> " << j;
    EXPECT_NEAR(scores[m].score, returns[1], 1e-6) << i << " -> " << j;
  }
  // By hand: every cycle through the flip returns s to 3 - s, mean |2 s - 3| = 2.
  const auto flip =
      std::find_if(graph.maps().begin(), graph.maps().end(),
                   [](const InitialMap& m) { return m.source == 0 && m.target == 1; });
  EXPECT_NEAR(scores[flip - graph.maps().begin()].score, 2.0, 1e-6);
  // A right map whose cycles never use 0 -> 1: each returns exactly.
  const auto right =
      std::find_if(graph.maps().begin(), graph.maps().end(),
                   [](const InitialMap& m) { return m.source == 2 && m.target == 3; });
  EXPECT_NEAR(scores[right - graph.maps().begin()].score, 0.0, 1e-6);
}

TEST(MapCycleScoresTest, MapsWithoutCyclesScoreZero) {
  ModelGraph graph(2);
  ASSERT_TRUE(graph.AddMap({0, 1, 1.0, {3, 2, 1, 0}}, {4, 4}).ok());
  const std::vector<MapCycleScore> scores = MapCycleScores(graph, LineShapes(2));
  ASSERT_EQ(scores.size(), 1u);
  EXPECT_EQ(scores[0].cycles, 0);
  EXPECT_EQ(scores[0].score, 0.0);
}

}  // namespace
}  // namespace cmaps
