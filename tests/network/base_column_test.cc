// BaseColumn (distances of G to one shape stored at base points only) against a plain
// reverse Dijkstra over every vertex of G (test::ReverseDijkstra), and against the
// full-column TargetColumn it replaces, through a sequence of candidate pairs added, kept
// or undone as the greedy of Sec. 5.3 does.
#include "network/internal/base_column.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <vector>

#include "network/internal/greedy_graph.h"
#include "network/internal/target_column.h"
#include "testing/network_collections.h"

namespace cmaps::network_internal {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A random G of Sec. 5's shape: every pair (b, j) of M_B gives base -> shape edges (X)
// and shape -> base edges (Y), some unmapped. quantised: weights in {1, 2, 3} (ties
// everywhere); otherwise random floats.
struct RandomG {
  VertexLayout layout;
  std::vector<std::vector<GraphEdge>> pairs;
};

RandomG MakeG(std::mt19937_64& rng, int n, int max_samples, int num_bases,
              bool quantised) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> counts(n);
  for (int& m : counts) m = 2 + static_cast<int>(rng() % (max_samples - 1));
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> bases(order.begin(), order.begin() + num_bases);
  RandomG g;
  g.layout = *VertexLayout::Create(counts, bases);
  auto weight = [&] {
    return quantised ? static_cast<float>(1 + rng() % 3)
                     : static_cast<float>(0.05 + unit(rng));
  };
  for (int b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b) continue;
      std::vector<GraphEdge> e;
      for (int u = 0; u < counts[b]; ++u) {
        if (unit(rng) < 0.1) continue;
        e.push_back({g.layout.vertex(b, u),
                     g.layout.vertex(j, static_cast<int>(rng() % counts[j])), weight()});
      }
      for (int s = 0; s < counts[j]; ++s) {
        if (unit(rng) < 0.1) continue;
        e.push_back({g.layout.vertex(j, s),
                     g.layout.vertex(b, static_cast<int>(rng() % counts[b])), weight()});
      }
      g.pairs.push_back(std::move(e));
    }
  }
  std::shuffle(g.pairs.begin(), g.pairs.end(), rng);
  return g;
}

struct Counts {
  int64_t checked = 0, tied = 0, differ_from_target_column = 0;
};

// Solves with the first `start` pairs, then adds the others one by one, keeping each
// with probability 1/2; after every step checks all columns against Brute and the old
// TargetColumn, and the reported changes against the images before and after.
void RunSteps(std::mt19937_64& rng, const RandomG& g, int start, Counts* total) {
  const VertexLayout& layout = g.layout;
  const int n = layout.num_shapes(), nv = layout.num_vertices();
  GreedyGraph graph(layout);
  ReverseGraph reverse(nv);
  std::vector<GraphEdge> kept;
  for (int p = 0; p < start; ++p) {
    for (const GraphEdge& e : g.pairs[p]) {
      graph.Add(e);
      reverse.Add(e);
      kept.push_back(e);
    }
  }
  ColumnScratch scratch(layout);
  std::vector<BaseColumn> columns;
  std::vector<TargetColumn> full;
  for (int j = 0; j < n; ++j) {
    columns.emplace_back(layout, j);
    columns.back().Solve(graph, scratch);
    full.emplace_back(layout, j, /*track_next=*/false);
    full.back().Solve(reverse);
  }
  Counts& counts = *total;
  auto check = [&](const char* when) {
    for (int j = 0; j < n; ++j) {
      const test::ReverseReference ref = test::ReverseDijkstra(layout, kept, j);
      for (int v = 0; v < nv; ++v) {
        SCOPED_TRACE(testing::Message() << when << " column " << j << " vertex " << v);
        const ColumnValue got = columns[j].Value(graph, v);
        ASSERT_EQ(got.distance, ref.distance[v]);
        ASSERT_EQ(got.distance, full[j].distance()[v]);
        ++counts.checked;
        if (ref.images[v].empty()) {
          ASSERT_EQ(got.image, kUnmapped);
          continue;
        }
        ASSERT_TRUE(ref.images[v].count(got.image)) << got.image;
        if (ref.images[v].size() == 1) {
          ASSERT_EQ(got.image, full[j].image()[v]);
        } else {
          ++counts.tied;
          counts.differ_from_target_column += got.image != full[j].image()[v];
        }
      }
    }
  };
  check("solve");
  std::vector<std::pair<int, int>> changed;
  for (size_t p = start; p < g.pairs.size(); ++p) {
    const std::vector<GraphEdge>& added = g.pairs[p];
    for (const GraphEdge& e : added) {
      graph.Add(e);
      reverse.Add(e);
    }
    const bool keep = rng() % 2 == 0;
    for (int j = 0; j < n; ++j) {
      std::vector<int> before(nv);
      for (const GraphEdge& e : added) graph.RemoveLast(e);  // images before the pair
      for (int v = 0; v < nv; ++v) before[v] = columns[j].Image(graph, v);
      for (const GraphEdge& e : added) graph.Add(e);
      columns[j].AddEdges(graph, added, scratch, &changed);
      full[j].AddEdges(reverse, added, /*log=*/!keep);
      std::vector<std::pair<int, int>> want;
      for (int v = 0; v < nv; ++v) {
        if (columns[j].Image(graph, v) != before[v]) want.push_back({v, before[v]});
      }
      ASSERT_EQ(changed, want) << "column " << j << " pair " << p;
    }
    if (keep) {
      kept.insert(kept.end(), added.begin(), added.end());
      for (BaseColumn& c : columns) c.ClearLog();
      for (TargetColumn& c : full) c.ClearLog();
      check("kept");
    } else {
      for (BaseColumn& c : columns) c.Undo();
      for (TargetColumn& c : full) c.Undo();
      for (auto it = added.rbegin(); it != added.rend(); ++it) {
        graph.RemoveLast(*it);
        reverse.RemoveLast(it->to);
      }
      check("undone");
    }
    if (testing::Test::HasFatalFailure()) return;
  }
}

TEST(BaseColumnTest, HandBuiltGraph) {
  // Bases 0 and 2 (2 samples each), shapes 1 and 3 (one sample each, not base).
  const VertexLayout layout = *VertexLayout::Create({2, 1, 2, 1}, {0, 2});
  // Vertices 0:{0,1} 1:{2} 2:{3,4} 3:{5}. Towards S_3 = {5}: base 3 directly, the
  // non-base 2 through base 3, bases 0 and 1 through the non-base 2; base 4 not at all.
  GreedyGraph graph(layout);
  for (const GraphEdge& e : std::vector<GraphEdge>{
           {0, 2, 0.5f}, {2, 3, 0.5f}, {3, 5, 1.0f}, {5, 3, 1.0f}, {1, 2, 2.0f}}) {
    graph.Add(e);
  }
  ColumnScratch scratch(layout);
  BaseColumn column(layout, 3);
  column.Solve(graph, scratch);
  EXPECT_EQ(column.Value(graph, 3).distance, 1.0f);  // base sample 3 -> 5
  EXPECT_EQ(column.Value(graph, 2).distance, 1.5f);  // non-base: 2 -> 3 -> 5
  EXPECT_EQ(column.Value(graph, 0).distance, 2.0f);  // base: 0 -> 2 -> 3 -> 5
  EXPECT_EQ(column.Value(graph, 1).distance, 3.5f);
  EXPECT_EQ(column.Value(graph, 4).distance, kInf);
  EXPECT_EQ(column.Image(graph, 4), kUnmapped);
  EXPECT_EQ(column.Image(graph, 5), 0);
  EXPECT_EQ(column.Image(graph, 0), 0);
  // A shortcut 1 -> 5 changes a distance but no image; 4 -> 2 maps base 4.
  std::vector<std::pair<int, int>> changed;
  const std::vector<GraphEdge> shortcut = {{1, 5, 0.25f}, {4, 2, 0.125f}};
  for (const GraphEdge& e : shortcut) graph.Add(e);
  column.AddEdges(graph, shortcut, scratch, &changed);
  EXPECT_EQ(column.Value(graph, 1).distance, 0.25f);
  EXPECT_EQ(column.Value(graph, 4).distance, 1.625f);  // 4 -> 2 -> 3 -> 5
  EXPECT_EQ(changed, (std::vector<std::pair<int, int>>{{4, kUnmapped}}));
  column.Undo();
  for (auto it = shortcut.rbegin(); it != shortcut.rend(); ++it) graph.RemoveLast(*it);
  EXPECT_EQ(column.Value(graph, 1).distance, 3.5f);
  EXPECT_EQ(column.Value(graph, 4).distance, kInf);
}

// 30 random graphs of 2-7 shapes with `samples` samples and 1-3 bases, each through a
// random number of its candidate pairs (RunSteps checks every step).
Counts RunRandomGraphs(uint64_t seed, int samples, bool quantised) {
  std::mt19937_64 rng(seed);
  Counts total;
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(trial);
    const int n = 2 + static_cast<int>(rng() % 6);
    const int bases = 1 + static_cast<int>(rng() % std::min(n, 3));
    const RandomG g = MakeG(rng, n, samples, bases, quantised);
    RunSteps(rng, g, static_cast<int>(rng() % (g.pairs.size() + 1)), &total);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return total;
}

TEST(BaseColumnTest, MatchesAFullDijkstraThroughAddsAndUndos) {
  const Counts total = RunRandomGraphs(7, 8, /*quantised=*/false);
  if (HasFatalFailure()) return;
  EXPECT_GT(total.checked, 10000);
  // Random float weights: no tie, so the images are those of TargetColumn everywhere.
  EXPECT_EQ(total.tied, 0);
}

TEST(BaseColumnTest, TiesGiveAShortestPathImage) {
  const Counts total = RunRandomGraphs(11, 6, /*quantised=*/true);
  if (HasFatalFailure()) return;
  EXPECT_GT(total.tied, 300);  // the test does reach ties
  std::cout << total.tied << " tied of " << total.checked << " vertex values, "
            << total.differ_from_target_column
            << " with another image than TargetColumn\n";
}

}  // namespace
}  // namespace cmaps::network_internal
