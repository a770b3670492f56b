// QueryIndex: every lookup of many random networks checked against a plain Dijkstra on
// G from the query point (images, distances, paths and routes).
#include "cmaps/network/query_index.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "testing/network_collections.h"

namespace cmaps {
namespace {

using test::BruteGraph;

// Random M_seed: random sizes, bases, pairs (not always connected), maps with kUnmapped
// entries and random weights; quantised weights make ties common.
Network RandomNetwork(std::mt19937_64& rng, bool quantised) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 2 + static_cast<int>(rng() % 6);
  std::vector<int> counts(n);
  for (int& m : counts) m = 2 + static_cast<int>(rng() % 10);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int num_bases = 1 + static_cast<int>(rng() % std::min(n, 3));
  std::vector<int> bases(order.begin(), order.begin() + num_bases);
  const double keep = 0.4 + 0.6 * unit(rng);
  const double unmapped = unit(rng) < 0.5 ? 0.0 : 0.2;
  std::vector<SeedPair> seed;
  for (int b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b || unit(rng) > keep) continue;
      SeedPair p;
      p.base = b;
      p.shape = j;
      auto weight = [&] {
        return quantised ? static_cast<float>(1 + rng() % 3)
                         : static_cast<float>(0.01 + unit(rng));
      };
      for (int u = 0; u < counts[b]; ++u) {
        p.x.push_back(unit(rng) < unmapped ? kUnmapped
                                           : static_cast<int>(rng() % counts[j]));
        p.x_weights.push_back(p.x.back() == kUnmapped ? INFINITY : weight());
      }
      for (int s = 0; s < counts[j]; ++s) {
        p.y.push_back(unit(rng) < unmapped ? kUnmapped
                                           : static_cast<int>(rng() % counts[b]));
        p.y_weights.push_back(p.y.back() == kUnmapped ? INFINITY : weight());
      }
      seed.push_back(std::move(p));
    }
  }
  absl::StatusOr<Network> network = Network::Create(counts, bases, std::move(seed));
  EXPECT_TRUE(network.ok()) << network.status();
  return *std::move(network);
}

struct Coverage {
  int unreachable = 0;
  int long_routes = 0;  // routes through more than one intermediate shape
};

void CheckAgainstDijkstra(const Network& network, Coverage* coverage) {
  const BruteGraph g(network);
  const int n = network.num_shapes();
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s < network.num_samples(i); ++s) {
      const int v = g.offset[i] + s;
      const std::vector<double> d = g.Dijkstra(v);
      for (int j = 0; j < n; ++j) {
        SCOPED_TRACE(testing::Message() << "i=" << i << " s=" << s << " j=" << j);
        double best = INFINITY;
        for (int t = g.offset[j]; t < g.offset[j + 1]; ++t) best = std::min(best, d[t]);
        if (i == j) best = 0.0;
        absl::StatusOr<PointLookup> r = network.Lookup(i, s, j, /*with_route=*/true);
        ASSERT_TRUE(r.ok()) << r.status();
        absl::StatusOr<PointMap> map = network.MapSamples(i, j);
        ASSERT_TRUE(map.ok());
        EXPECT_EQ((*map)[s], r->image);
        float image_distance = 0.0f;
        EXPECT_EQ(network.index().Image(i, s, j, &image_distance), r->image);
        if (std::isinf(best)) {
          EXPECT_TRUE(std::isinf(image_distance));
          EXPECT_EQ(r->image, kUnmapped);
          EXPECT_TRUE(std::isinf(r->distance));
          EXPECT_TRUE(r->route.empty());
          ++coverage->unreachable;
          continue;
        }
        const double tol = 1e-5 * (1.0 + best);
        ASSERT_NE(r->image, kUnmapped);
        EXPECT_NEAR(r->distance, best, tol);
        EXPECT_NEAR(image_distance, best, tol);
        if (i == j) {
          EXPECT_EQ(r->image, s);
          EXPECT_THAT(r->route, testing::ElementsAre(i));
          continue;
        }
        EXPECT_NEAR(d[g.offset[j] + r->image], best, tol);
        // The path is a path of G from (i, s) to the image, as long as the distance.
        absl::StatusOr<std::vector<int>> path = network.index().Path(i, s, j);
        ASSERT_TRUE(path.ok()) << path.status();
        ASSERT_GE(path->size(), 2u);
        EXPECT_EQ(path->front(), v);
        EXPECT_EQ(path->back(), g.offset[j] + r->image);
        double length = 0.0;
        std::vector<int> shapes;
        for (size_t k = 0; k < path->size(); ++k) {
          shapes.push_back(g.shape_of[(*path)[k]]);
          if (k > 0) length += g.Weight((*path)[k - 1], (*path)[k]);
        }
        EXPECT_NEAR(length, best, tol);
        EXPECT_EQ(r->route, shapes);
        if (shapes.size() > 3) ++coverage->long_routes;
        // Only the last vertex is in S_j.
        for (size_t k = 0; k + 1 < shapes.size(); ++k) EXPECT_NE(shapes[k], j);
      }
    }
  }
}

TEST(QueryIndexTest, MatchesDijkstraOnRandomNetworks) {
  std::mt19937_64 rng(7);
  Coverage coverage;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    CheckAgainstDijkstra(RandomNetwork(rng, /*quantised=*/trial % 3 == 0), &coverage);
    if (HasFatalFailure()) return;
  }
  // The instances exercise both unreachable targets and multi-hop routes.
  EXPECT_GT(coverage.unreachable, 0);
  EXPECT_GT(coverage.long_routes, 0);
  std::cout << "unreachable " << coverage.unreachable << ", long routes "
            << coverage.long_routes << "\n";
}

TEST(QueryIndexTest, MemoryIsPerBasePoint) {
  // 3 shapes x 4 samples, base 0 only: table 3 targets x 4 base points x 12 bytes.
  std::vector<SeedPair> seed;
  for (int j : {1, 2}) {
    SeedPair p;
    p.base = 0;
    p.shape = j;
    p.x = {0, 1, 2, 3};
    p.y = {0, 1, 2, 3};
    p.x_weights.assign(4, 1.0f);
    p.y_weights.assign(4, 1.0f);
    seed.push_back(p);
  }
  absl::StatusOr<Network> network = Network::Create({4, 4, 4}, {0}, seed);
  ASSERT_TRUE(network.ok()) << network.status();
  EXPECT_GE(network->index().MemoryBytes(), 3u * 4u * 12u);
  EXPECT_LT(network->index().MemoryBytes(), 3u * 4u * 12u + 200u);
  // Shape 1 -> shape 2 goes through the base: 1 -> 0 -> 2, distance 2.
  absl::StatusOr<PointLookup> r = network->Lookup(1, 3, 2, /*with_route=*/true);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->image, 3);
  EXPECT_DOUBLE_EQ(r->distance, 2.0);
  EXPECT_THAT(r->route, testing::ElementsAre(1, 0, 2));
  // The route costs O(|B|^2) where the image costs O(|B|): only on request.
  absl::StatusOr<PointLookup> plain = network->Lookup(1, 3, 2);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->image, 3);
  EXPECT_DOUBLE_EQ(plain->distance, 2.0);
  EXPECT_TRUE(plain->route.empty());
}

TEST(QueryIndexTest, RejectsBadIdsAndBadGraphs) {
  std::vector<SeedPair> seed(1);
  seed[0].base = 0;
  seed[0].shape = 1;
  seed[0].x = {0, 1};
  seed[0].y = {1, 0};
  seed[0].x_weights = {1.0f, 1.0f};
  seed[0].y_weights = {1.0f, 1.0f};
  absl::StatusOr<Network> network = Network::Create({2, 2}, {0}, seed);
  ASSERT_TRUE(network.ok());
  EXPECT_FALSE(network->Lookup(2, 0, 0).ok());
  EXPECT_FALSE(network->Lookup(0, 2, 1).ok());
  EXPECT_FALSE(network->Lookup(-1, 0, 1).ok());
  EXPECT_FALSE(network->MapSamples(0, 5).ok());

  auto bad = seed;
  bad[0].x[1] = 2;  // outside S_1
  EXPECT_FALSE(Network::Create({2, 2}, {0}, bad).ok());
  bad = seed;
  bad[0].y_weights[0] = -1.0f;
  EXPECT_FALSE(Network::Create({2, 2}, {0}, bad).ok());
  bad = seed;
  bad[0].base = 1;  // not a base shape
  EXPECT_FALSE(Network::Create({2, 2}, {0}, bad).ok());
  bad = seed;
  bad.push_back(seed[0]);  // duplicate pair
  EXPECT_FALSE(Network::Create({2, 2}, {0}, bad).ok());
  EXPECT_FALSE(Network::Create({2, 2}, {0, 0}, seed).ok());
  EXPECT_FALSE(Network::Create({2, 0}, {0}, seed).ok());

  // Non-base points may only point at base points.
  VertexLayout layout = *VertexLayout::Create({2, 2, 2}, {0});
  const GraphEdge spoke_to_spoke[] = {{2, 4, 1.0f}};
  EXPECT_FALSE(QueryIndex::Build(layout, spoke_to_spoke).ok());
}

}  // namespace
}  // namespace cmaps
