// BuildNetwork (Sec. 5): ground truth recovered from perfect maps, the spanning tree
// against Prim's algorithm, and the incremental greedy against a from-scratch replay of
// the acceptance rule (Network::Create + EvaluateQuality per candidate).
#include "cmaps/network/network.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <tuple>

#include "cmaps/network/edge_weights.h"
#include "cmaps/network/network_codec.h"
#include "cmaps/network/quality.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

using test::BruteGraph;
using test::Collection;
using test::MakeBaseMaps;
using test::MakeCollection;

TEST(NetworkTest, DefaultOptionsValidate) {
  EXPECT_TRUE(NetworkOptions().Validate().ok());
  NetworkOptions o;
  o.hop_cost = 0.0;
  EXPECT_FALSE(o.Validate().ok());
  o = NetworkOptions();
  o.max_sampled_cycles = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = NetworkOptions();
  o.edge_neighbors = 0;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(NetworkTest, PerfectMapsGiveTheGroundTruth) {
  const Collection c = MakeCollection(6, 30, 0.01, 1);
  const std::vector<BaseMaps> bases = MakeBaseMaps(c, {0, 2}, 0.0, 0.0, 2);
  const double sigma = CollectionSigma(c.shapes);
  NetworkSummary summary;
  absl::StatusOr<Network> network =
      BuildNetwork(c.shapes, bases, sigma, NetworkOptions(), &summary);
  ASSERT_TRUE(network.ok()) << network.status();
  EXPECT_EQ(summary.num_pairs, 10);
  EXPECT_EQ(summary.tree_pairs, 5);
  EXPECT_EQ(summary.candidates_considered, 5);
  EXPECT_THAT(network->base_shapes(), testing::ElementsAre(0, 2));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      absl::StatusOr<PointMap> phi = network->MapSamples(i, j);
      ASSERT_TRUE(phi.ok());
      for (int s = 0; s < 30; ++s) EXPECT_EQ((*phi)[s], c.TrueImage(i, s, j));
    }
  }
  absl::StatusOr<QualityReport> q = EvaluateQuality(*network, c.shapes, sigma);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_NEAR(q->cycle.max, 0.0, 1e-9);
  EXPECT_LT(q->neighbor.mean, 1.0);  // only the sampling noise of the copies
  std::cout << summary.BriefReport() << "\n" << q->BriefReport() << "\n";
}

// Independent align_2 (Sec. 5.1) and Prim's MST over shapes with parallel edges.
double PrimWeight(const Collection& c, const std::vector<BaseMaps>& bases, double sigma) {
  const int n = static_cast<int>(c.shapes.size());
  std::vector<std::vector<double>> w(n, std::vector<double>(n, INFINITY));
  for (const BaseMaps& b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b.base) continue;
      int align = 0;
      for (int u = 0; u < c.shapes[b.base].num_samples(); ++u) {
        const int t = b.x[j][u];
        if (t == kUnmapped || b.y[j][t] == kUnmapped) continue;
        if (c.shapes[b.base].distances(u, b.y[j][t]) <= 2 * sigma) ++align;
      }
      const double weight = align > 0 ? 1.0 / align : 1e9;
      w[b.base][j] = w[j][b.base] = std::min(w[b.base][j], weight);
    }
  }
  std::vector<char> in(n, 0);
  std::vector<double> best(n, INFINITY);
  best[0] = 0;
  double total = 0;
  for (int step = 0; step < n; ++step) {
    int v = -1;
    for (int u = 0; u < n; ++u) {
      if (!in[u] && (v < 0 || best[u] < best[v])) v = u;
    }
    in[v] = 1;
    total += best[v];
    for (int u = 0; u < n; ++u) best[u] = std::min(best[u], w[v][u]);
  }
  return total;
}

TEST(NetworkTest, TreeIsAMinimumSpanningTree) {
  for (uint64_t seed : {3, 4, 5}) {
    const Collection c = MakeCollection(7, 25, 0.02, seed);
    const std::vector<BaseMaps> bases = MakeBaseMaps(c, {1, 4, 6}, 0.4, 0.05, seed + 10);
    const double sigma = CollectionSigma(c.shapes);
    NetworkOptions options;
    options.augment = false;
    absl::StatusOr<Network> network = BuildNetwork(c.shapes, bases, sigma, options);
    ASSERT_TRUE(network.ok()) << network.status();
    ASSERT_EQ(network->seed().size(), 6u);
    double total = 0;
    for (const SeedPair& p : network->seed()) {
      EXPECT_TRUE(p.in_tree);
      total += std::isinf(p.align_weight) ? 1e9 : p.align_weight;
    }
    EXPECT_NEAR(total, PrimWeight(c, bases, sigma), 1e-9);
  }
}

// The acceptance rule of Sec. 5.3 replayed from scratch for every candidate: returns the
// (base, shape) pairs of M_seed in the order they were accepted (tree first).
std::vector<std::pair<int, int>> ReplayGreedy(const Collection& c,
                                              const std::vector<BaseMaps>& bases,
                                              double sigma,
                                              const NetworkOptions& options) {
  const int n = static_cast<int>(c.shapes.size());
  std::vector<int> counts, base_ids;
  for (const Shape& s : c.shapes) counts.push_back(s.num_samples());
  for (const BaseMaps& b : bases) base_ids.push_back(b.base);
  std::vector<KnnGraph> knn;
  for (const Shape& s : c.shapes) knn.emplace_back(s.distances, options.edge_neighbors);
  struct Item {
    double weight;
    SeedPair pair;
  };
  std::vector<Item> all;
  for (const BaseMaps& b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b.base) continue;
      SeedPair p;
      p.base = b.base;
      p.shape = j;
      p.x = b.x[j];
      p.y = b.y[j];
      p.x_weights = *MapEdgeWeights(c.shapes[b.base].distances, knn[b.base],
                                    c.shapes[j].distances, p.x, options.hop_cost);
      p.y_weights = *MapEdgeWeights(c.shapes[j].distances, knn[j],
                                    c.shapes[b.base].distances, p.y, options.hop_cost);
      int align = 0;
      for (int u = 0; u < c.shapes[b.base].num_samples(); ++u) {
        const int t = p.x[u];
        if (t == kUnmapped || p.y[t] == kUnmapped) continue;
        if (c.shapes[b.base].distances(u, p.y[t]) <= 2 * sigma) ++align;
      }
      all.push_back({align > 0 ? 1.0 / align : INFINITY, p});
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Item& a, const Item& b) {
    if (a.weight != b.weight) return a.weight < b.weight;
    return std::tie(a.pair.base, a.pair.shape) < std::tie(b.pair.base, b.pair.shape);
  });
  // Kruskal with a naive component labelling.
  std::vector<int> comp(n);
  std::iota(comp.begin(), comp.end(), 0);
  std::vector<SeedPair> seed;
  std::vector<SeedPair> candidates;
  std::vector<std::pair<int, int>> chosen;
  for (const Item& item : all) {
    const int a = comp[item.pair.base], b = comp[item.pair.shape];
    if (a == b) {
      candidates.push_back(item.pair);
      continue;
    }
    for (int& x : comp) {
      if (x == a) x = b;
    }
    seed.push_back(item.pair);
    chosen.push_back({item.pair.base, item.pair.shape});
  }
  QualityOptions q;
  q.neighbors = options.quality_neighbors;
  q.max_sampled_cycles = options.max_sampled_cycles;
  q.seed = options.seed;
  auto criteria = [&](const std::vector<SeedPair>& pairs) {
    absl::StatusOr<Network> net = Network::Create(counts, base_ids, pairs);
    EXPECT_TRUE(net.ok()) << net.status();
    absl::StatusOr<QualityReport> r = EvaluateQuality(*net, c.shapes, sigma, q);
    EXPECT_TRUE(r.ok());
    return std::make_pair(r->qual_cycle, options.compare_max_neighbor_quality
                                             ? r->qual_nb
                                             : r->mean_map_nb);
  };
  auto [current_cycle, current_nb] = criteria(seed);
  for (const SeedPair& p : candidates) {
    seed.push_back(p);
    const auto [cycle, nb] = criteria(seed);
    const double bound = options.relax_cycle_bound
                             ? std::max(options.max_cycle_quality, current_cycle)
                             : options.max_cycle_quality;
    if (cycle <= bound && nb < current_nb) {
      current_nb = nb;
      current_cycle = cycle;
      chosen.push_back({p.base, p.shape});
    } else {
      seed.pop_back();
    }
  }
  return chosen;
}

TEST(NetworkTest, IncrementalGreedyMatchesAFromScratchReplay) {
  int accepted_somewhere = 0, refused_somewhere = 0;
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE(trial);
    const Collection c = MakeCollection(6, 24, 0.02, 100 + trial);
    // Base 0: perfect-looking but torn maps (they win the MST); bases 3 and 5: honest
    // maps with random errors (candidates that can repair the torn regions).
    std::vector<BaseMaps> bases = MakeBaseMaps(c, {0}, 0.0, 0.0, 7 + trial);
    for (int j = 1; j < 6; ++j) {
      test::ScrambleRegion(c, &bases[0], j, 0.3, 50 * trial + j);
    }
    for (BaseMaps& b : MakeBaseMaps(c, {3, 5}, 0.05 + 0.05 * trial,
                                    trial == 3 ? 0.05 : 0.0, 9 + trial)) {
      bases.push_back(std::move(b));
    }
    const double sigma = CollectionSigma(c.shapes);
    NetworkOptions options;
    options.compare_max_neighbor_quality = trial == 2;
    options.max_cycle_quality = trial == 1 ? 1.0 : 3.0;
    options.relax_cycle_bound = trial == 3;
    NetworkSummary summary;
    absl::StatusOr<Network> network =
        BuildNetwork(c.shapes, bases, sigma, options, &summary);
    ASSERT_TRUE(network.ok()) << network.status();
    std::vector<std::pair<int, int>> got;
    for (const SeedPair& p : network->seed()) {
      if (p.in_tree) got.push_back({p.base, p.shape});
    }
    for (const SeedPair& p : network->seed()) {
      if (!p.in_tree) got.push_back({p.base, p.shape});
    }
    const std::vector<std::pair<int, int>> want = ReplayGreedy(c, bases, sigma, options);
    EXPECT_EQ(got, want);
    EXPECT_EQ(summary.candidates_considered, 15 - 5);
    EXPECT_EQ(summary.candidates_accepted + summary.rejected_by_cycle +
                  summary.rejected_by_neighbor,
              summary.candidates_considered);
    std::cout << summary.BriefReport() << "\n";
    accepted_somewhere += summary.candidates_accepted;
    refused_somewhere += summary.rejected_by_cycle + summary.rejected_by_neighbor;
    // The greedy's incremental state equals a from-scratch evaluation of the result.
    QualityOptions q;
    q.seed = options.seed;
    q.max_sampled_cycles = options.max_sampled_cycles;
    absl::StatusOr<QualityReport> r = EvaluateQuality(*network, c.shapes, sigma, q);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(summary.cycle_after, r->qual_cycle, 1e-9);
    EXPECT_NEAR(summary.neighbor_after,
                options.compare_max_neighbor_quality ? r->qual_nb : r->mean_map_nb, 1e-9);
    EXPECT_LE(summary.neighbor_after, summary.neighbor_before);
  }
  EXPECT_GT(accepted_somewhere, 0);
  EXPECT_GT(refused_somewhere, 0);
}

TEST(NetworkTest, LookupsOfABuiltNetworkFollowG) {
  // Unmapped entries and different sample counts: lookups still match Dijkstra.
  const Collection c = MakeCollection(5, 20, 0.02, 9, /*vary_sizes=*/true);
  const std::vector<BaseMaps> bases = MakeBaseMaps(c, {2, 4}, 0.2, 0.1, 4);
  absl::StatusOr<Network> network =
      BuildNetwork(c.shapes, bases, CollectionSigma(c.shapes), NetworkOptions());
  ASSERT_TRUE(network.ok()) << network.status();
  const BruteGraph g(*network);
  for (int i = 0; i < 5; ++i) {
    for (int s = 0; s < network->num_samples(i); s += 3) {
      const std::vector<double> d = g.Dijkstra(g.offset[i] + s);
      for (int j = 0; j < 5; ++j) {
        if (j == i) continue;
        double best = INFINITY;
        for (int t = g.offset[j]; t < g.offset[j + 1]; ++t) best = std::min(best, d[t]);
        absl::StatusOr<PointLookup> r = network->Lookup(i, s, j);
        ASSERT_TRUE(r.ok());
        if (std::isinf(best)) {
          EXPECT_EQ(r->image, kUnmapped);
        } else {
          EXPECT_NEAR(r->distance, best, 1e-5 * (1 + best));
        }
      }
    }
  }
}

TEST(NetworkTest, ThreadCountDoesNotChangeTheResult) {
  // 16 shapes of 256 samples: |V| n = 65536, the size from which the seed search, the
  // query index and the quality run their OpenMP branches (below it all are serial).
  const auto c = MakeCollection(16, 256, 0.01, 21);
  const auto bases = MakeBaseMaps(c, {0, 7}, 0.15, 0.05, 22);
  const double sigma = CollectionSigma(c.shapes);
  const int threads = omp_get_max_threads();
  std::vector<absl::StatusOr<Network>> networks;
  std::vector<absl::StatusOr<QualityReport>> reports;
  for (const int t : {1, 2}) {
    omp_set_num_threads(t);
    NetworkSummary summary;
    networks.push_back(BuildNetwork(c.shapes, bases, sigma, NetworkOptions(), &summary));
    // The greedy tried candidates: SeedSearch::Try (and its undo) ran.
    EXPECT_GT(summary.candidates_considered, 0);
    ASSERT_TRUE(networks.back().ok()) << networks.back().status();
    reports.push_back(EvaluateQuality(*networks.back(), c.shapes, sigma));
    ASSERT_TRUE(reports.back().ok()) << reports.back().status();
  }
  omp_set_num_threads(threads);
  const Network& a = *networks[0];
  const Network& b = *networks[1];
  ASSERT_EQ(a.seed().size(), b.seed().size());
  for (size_t k = 0; k < a.seed().size(); ++k) {
    const SeedPair& x = a.seed()[k];
    const SeedPair& y = b.seed()[k];
    EXPECT_EQ(x.base, y.base);
    EXPECT_EQ(x.shape, y.shape);
    EXPECT_EQ(x.in_tree, y.in_tree);
    EXPECT_EQ(x.align_weight, y.align_weight);
    EXPECT_EQ(x.x_weights, y.x_weights);
    EXPECT_EQ(x.y_weights, y.y_weights);
  }
  for (int i = 0; i < 16; i += 5) {
    for (int j = 0; j < 16; j += 3) {
      EXPECT_EQ(*a.MapSamples(i, j), *b.MapSamples(i, j)) << i << " " << j;
    }
  }
  EXPECT_EQ(reports[0]->neighbor.mean, reports[1]->neighbor.mean);
  EXPECT_EQ(reports[0]->cycle.mean, reports[1]->cycle.mean);
  EXPECT_EQ(reports[0]->qual_cycle, reports[1]->qual_cycle);
  EXPECT_EQ(reports[0]->qual_nb, reports[1]->qual_nb);
}

TEST(NetworkTest, RejectsInputsThatDoNotFit) {
  const Collection c = MakeCollection(4, 10, 0.02, 1);
  const std::vector<BaseMaps> good = MakeBaseMaps(c, {0, 1}, 0.1, 0.0, 2);
  const double sigma = CollectionSigma(c.shapes);
  const NetworkOptions o;
  EXPECT_TRUE(BuildNetwork(c.shapes, good, sigma, o).ok());
  EXPECT_FALSE(BuildNetwork(c.shapes, {}, sigma, o).ok());
  EXPECT_FALSE(BuildNetwork(c.shapes, good, 0.0, o).ok());
  EXPECT_FALSE(BuildNetwork(c.shapes, good, NAN, o).ok());
  EXPECT_FALSE(BuildNetwork({}, good, sigma, o).ok());
  auto bad = good;
  bad[1].base = 0;  // twice
  EXPECT_FALSE(BuildNetwork(c.shapes, bad, sigma, o).ok());
  bad = good;
  bad[0].base = 7;
  EXPECT_FALSE(BuildNetwork(c.shapes, bad, sigma, o).ok());
  bad = good;
  bad[0].x[2].pop_back();
  EXPECT_FALSE(BuildNetwork(c.shapes, bad, sigma, o).ok());
  bad = good;
  bad[0].y[3][0] = 10;  // not a base sample
  EXPECT_FALSE(BuildNetwork(c.shapes, bad, sigma, o).ok());
  bad = good;
  bad[1].y.pop_back();
  EXPECT_FALSE(BuildNetwork(c.shapes, bad, sigma, o).ok());
  NetworkOptions invalid;
  invalid.quality_neighbors = 0;
  EXPECT_FALSE(BuildNetwork(c.shapes, good, sigma, invalid).ok());
  // A single shape is its own base: only the identity.
  std::vector<Shape> one = {c.shapes[0]};
  BaseMaps alone;
  alone.base = 0;
  alone.x.resize(1);
  alone.y.resize(1);
  absl::StatusOr<Network> single = BuildNetwork(one, {alone}, sigma, o);
  ASSERT_TRUE(single.ok()) << single.status();
  EXPECT_EQ(single->Lookup(0, 3, 0)->image, 3);
}

}  // namespace
}  // namespace cmaps

namespace cmaps {
namespace {

// The base loop adds one base at a time; a NetworkCache kept across the calls must give
// the networks of fresh calls, byte for byte, and reuse only pairs whose maps it saw.
TEST(NetworkCacheTest, KeptAcrossBasesGivesTheNetworksOfFreshBuilds) {
  const Collection c = MakeCollection(8, 30, 0.01, 11);
  const std::vector<BaseMaps> all = MakeBaseMaps(c, {1, 5, 2}, 0.15, 0.05, 12);
  const double sigma = CollectionSigma(c.shapes);
  NetworkCache cache;
  for (size_t b = 1; b <= all.size(); ++b) {
    const std::vector<BaseMaps> bases(all.begin(), all.begin() + b);
    NetworkSummary cached_summary, fresh_summary;
    const absl::StatusOr<Network> cached =
        BuildNetwork(c.shapes, bases, sigma, NetworkOptions(), &cached_summary, &cache);
    const absl::StatusOr<Network> fresh =
        BuildNetwork(c.shapes, bases, sigma, NetworkOptions(), &fresh_summary);
    ASSERT_TRUE(cached.ok() && fresh.ok());
    EXPECT_EQ(EncodeNetwork(*cached), EncodeNetwork(*fresh)) << b << " bases";
    EXPECT_EQ(cached_summary.pairs_reused, static_cast<int>(b - 1) * 7);
    EXPECT_EQ(fresh_summary.pairs_reused, 0);
  }
  // Other maps for base 5 (as a different joint optimisation would give): its pairs
  // are weighed again, the others reused.
  std::vector<BaseMaps> changed = all;
  changed[1] = MakeBaseMaps(c, {5}, 0.3, 0.05, 99).front();
  NetworkSummary summary;
  const absl::StatusOr<Network> cached =
      BuildNetwork(c.shapes, changed, sigma, NetworkOptions(), &summary, &cache);
  const absl::StatusOr<Network> fresh =
      BuildNetwork(c.shapes, changed, sigma, NetworkOptions());
  ASSERT_TRUE(cached.ok() && fresh.ok());
  EXPECT_EQ(EncodeNetwork(*cached), EncodeNetwork(*fresh));
  EXPECT_EQ(summary.pairs_reused, 14);
  // Another sigma empties the cache.
  EXPECT_TRUE(
      BuildNetwork(c.shapes, changed, 1.5 * sigma, NetworkOptions(), &summary, &cache)
          .ok());
  EXPECT_EQ(summary.pairs_reused, 0);
  EXPECT_GT(cache.MemoryBytes(), 0u);
}

}  // namespace
}  // namespace cmaps
