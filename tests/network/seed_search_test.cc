// SeedSearch (the greedy of Sec. 5.3 with its columns at base points only): after the
// start and after every candidate, every phi_ij of its state against a plain reverse
// Dijkstra over all of G and against the full columns of TargetColumn that it replaces
// (kept alongside, updated and undone with the same edges), its criteria against a
// from-scratch evaluation of its maps, and its decision against the rule applied to the
// maps of the full columns with the candidate.
#include "network/internal/seed_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <tuple>

#include "cmaps/network/edge_weights.h"
#include "network/internal/quality_terms.h"
#include "network/internal/target_column.h"
#include "testing/network_collections.h"

namespace cmaps::network_internal {
namespace {

using test::Collection;
using test::MakeBaseMaps;
using test::MakeCollection;

struct Pair {
  double weight;  // 1 / align_2 (Sec. 5.1)
  int base, shape;
  std::vector<GraphEdge> edges;
};

// The pairs of M_B with their eq 14 edges, in increasing align weight.
std::vector<Pair> MakePairs(const Collection& c, const std::vector<BaseMaps>& bases,
                            const VertexLayout& layout, double sigma,
                            const NetworkOptions& options) {
  const int n = static_cast<int>(c.shapes.size());
  std::vector<KnnGraph> knn;
  for (const Shape& s : c.shapes) knn.emplace_back(s.distances, options.edge_neighbors);
  std::vector<Pair> pairs;
  for (const BaseMaps& b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b.base) continue;
      const Shape &sb = c.shapes[b.base], &sj = c.shapes[j];
      const std::vector<float> xw = *MapEdgeWeights(
          sb.distances, knn[b.base], sj.distances, b.x[j], options.hop_cost);
      const std::vector<float> yw =
          *MapEdgeWeights(sj.distances, knn[j], sb.distances, b.y[j], options.hop_cost);
      Pair p{0.0, b.base, j, {}};
      int align = 0;
      for (int u = 0; u < sb.num_samples(); ++u) {
        if (b.x[j][u] == kUnmapped) continue;
        p.edges.push_back({layout.vertex(b.base, u), layout.vertex(j, b.x[j][u]), xw[u]});
        const int back = b.y[j][b.x[j][u]];
        if (back != kUnmapped && sb.distances(u, back) <= 2 * sigma) ++align;
      }
      for (int s = 0; s < sj.num_samples(); ++s) {
        if (b.y[j][s] == kUnmapped) continue;
        p.edges.push_back({layout.vertex(j, s), layout.vertex(b.base, b.y[j][s]), yw[s]});
      }
      p.weight = align > 0 ? 1.0 / align : INFINITY;
      pairs.push_back(std::move(p));
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.weight, a.base, a.shape) < std::tie(b.weight, b.base, b.shape);
  });
  return pairs;
}

struct Tally {
  int tried = 0, accepted = 0, refused = 0;
  int64_t tied = 0;
};

// Runs the greedy over the pairs of one collection with the checks of the file comment.
void CheckGreedy(const Collection& c, const std::vector<BaseMaps>& bases,
                 const NetworkOptions& options, Tally* tally) {
  const int n = static_cast<int>(c.shapes.size());
  std::vector<int> counts, base_ids;
  for (const Shape& s : c.shapes) counts.push_back(s.num_samples());
  for (const BaseMaps& b : bases) base_ids.push_back(b.base);
  const VertexLayout layout = *VertexLayout::Create(counts, base_ids);
  const double sigma = CollectionSigma(c.shapes);
  const std::vector<Pair> pairs = MakePairs(c, bases, layout, sigma, options);
  // Kruskal.
  std::vector<int> comp(n);
  std::iota(comp.begin(), comp.end(), 0);
  std::vector<GraphEdge> kept;
  std::vector<const Pair*> candidates;
  for (const Pair& p : pairs) {
    const int a = comp[p.base], b = comp[p.shape];
    if (a == b) {
      candidates.push_back(&p);
      continue;
    }
    for (int& x : comp) {
      if (x == a) x = b;
    }
    kept.insert(kept.end(), p.edges.begin(), p.edges.end());
  }
  ASSERT_FALSE(candidates.empty());

  SeedSearch search(c.shapes, layout, sigma, options);
  search.Start(kept);
  ReverseGraph reverse(layout.num_vertices());
  for (const GraphEdge& e : kept) reverse.Add(e);
  std::vector<TargetColumn> full;
  for (int j = 0; j < n; ++j) {
    full.emplace_back(layout, j, /*track_next=*/false);
    full.back().Solve(reverse);
  }
  std::vector<KnnGraph> quality_knn;
  for (const Shape& s : c.shapes) {
    quality_knn.emplace_back(s.distances, options.quality_neighbors);
  }
  // The criteria measure the maps into T and the cycles among T.
  const std::vector<int>& targets = search.targets();
  const int t = static_cast<int>(targets.size());
  const int bound = std::max(4, options.greedy_target_budget / n);
  EXPECT_EQ(t, options.greedy_target_budget == 0 ? n : std::min(n, bound));
  EXPECT_TRUE(std::is_sorted(targets.begin(), targets.end()));
  EXPECT_EQ(std::adjacent_find(targets.begin(), targets.end()), targets.end());
  auto among_targets = [&](int length) {
    int64_t total = 0;
    std::vector<Cycle> cycles =
        ChooseCycles(t, length, options.max_sampled_cycles, options.seed, &total);
    for (Cycle& y : cycles) {
      y = {targets[y.a], targets[y.b], y.c < 0 ? -1 : targets[y.c]};
    }
    return cycles;
  };
  const std::vector<Cycle> two = among_targets(2), three = among_targets(3);

  using Maps = std::vector<std::vector<PointMap>>;
  // The criteria evaluated from scratch on `phi`.
  // With `through` >= 0 and a sampled T, the cycle criterion also covers the cycles
  // (through, t) and (through, t, t') for t != t' in T without `through`.
  auto criteria = [&](const Maps& phi, int through = -1) {
    SeedCriteria want;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j : targets) {
        if (i == j) continue;
        const double m = NeighborTerms(c.shapes[i].distances, quality_knn[i],
                                       c.shapes[j].distances, phi[i][j], sigma)
                             .mean();
        sum += m;
        want.neighbor = std::max(want.neighbor, m);
      }
    }
    if (!options.compare_max_neighbor_quality) want.neighbor = sum / (t * (n - 1));
    for (const Cycle& y : two) {
      want.cycle = std::max(want.cycle, CycleTerms(c.shapes[y.a].distances, phi[y.a][y.b],
                                                   phi[y.b][y.a], {}, sigma)
                                            .mean());
    }
    std::vector<Cycle> cycles = three;
    if (through >= 0 && t < n) {
      for (int a : targets) {
        if (a == through) continue;
        cycles.push_back({through, a, -1});
        for (int b : targets) {
          if (b != a && b != through) cycles.push_back({through, a, b});
        }
      }
    }
    for (const Cycle& y : cycles) {
      const PointMap& back = phi[y.c < 0 ? y.b : y.c][y.a];
      const PointMap empty;
      want.cycle = std::max(want.cycle, CycleTerms(c.shapes[y.a].distances, phi[y.a][y.b],
                                                   y.c < 0 ? back : phi[y.b][y.c],
                                                   y.c < 0 ? empty : back, sigma)
                                            .mean());
    }
    return want;
  };
  // The maps of the full columns.
  auto full_maps = [&] {
    Maps phi(n, std::vector<PointMap>(n));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const std::span<const int> col = full[j].image();
        phi[i][j].assign(col.begin() + layout.offset(i),
                         col.begin() + layout.offset(i) + layout.num_samples(i));
      }
    }
    return phi;
  };
  // Checks the search's maps (G = `kept`) and its criteria; returns the criteria.
  auto check = [&]() -> SeedCriteria {
    Maps phi(n, std::vector<PointMap>(n));
    for (int j : targets) {
      const test::ReverseReference ref = test::ReverseDijkstra(layout, kept, j);
      for (int i = 0; i < n; ++i) {
        if (i == j) continue;
        phi[i][j] = search.Map(i, j);
        for (int s = 0; s < layout.num_samples(i); ++s) {
          const int v = layout.vertex(i, s);
          const std::set<int>& want = ref.images[v];
          EXPECT_TRUE(want.empty() ? phi[i][j][s] == kUnmapped : want.count(phi[i][j][s]))
              << "phi_" << i << j << "(" << s << ") = " << phi[i][j][s];
          if (want.size() > 1) {
            ++tally->tied;
          } else {
            EXPECT_EQ(phi[i][j][s], full[j].image()[v])
                << "phi_" << i << j << "(" << s << ")";
          }
        }
      }
    }
    const SeedCriteria want = criteria(phi);
    EXPECT_NEAR(search.criteria().cycle, want.cycle, 1e-9);
    EXPECT_NEAR(search.criteria().neighbor, want.neighbor, 1e-9);
    return want;
  };

  SeedCriteria current = check();
  for (const Pair* p : candidates) {
    SCOPED_TRACE(testing::Message()
                 << "candidate (" << p->base << ", " << p->shape << ")");
    const SeedSearch::Outcome outcome = search.Try(p->edges, p->shape);
    ++tally->tried;
    const bool accepted = outcome == SeedSearch::Outcome::kAccepted;
    // The decision of the full columns: the rule on their maps with the pair.
    const SeedCriteria before = criteria(full_maps(), p->shape);
    for (const GraphEdge& e : p->edges) reverse.Add(e);
    for (TargetColumn& column : full) column.AddEdges(reverse, p->edges, /*log=*/true);
    const SeedCriteria with = criteria(full_maps(), p->shape);
    const double bound = options.relax_cycle_bound
                             ? std::max(options.max_cycle_quality, before.cycle)
                             : options.max_cycle_quality;
    const bool rule = with.cycle <= bound && with.neighbor < current.neighbor;
    if (std::abs(with.neighbor - current.neighbor) > 1e-12) {
      EXPECT_EQ(accepted, rule);
    }
    if (accepted) {
      ++tally->accepted;
      kept.insert(kept.end(), p->edges.begin(), p->edges.end());
      for (TargetColumn& column : full) column.ClearLog();
      current = check();
    } else {
      ++tally->refused;
      for (TargetColumn& column : full) column.Undo();
      for (auto it = p->edges.rbegin(); it != p->edges.rend(); ++it) {
        reverse.RemoveLast(it->to);
      }
      check();
    }
    if (testing::Test::HasFailure()) return;
  }
}

TEST(SeedSearchTest, SmallCollection) {
  // Six shapes of 12 samples; base 0 torn (wins the tree), bases 2 and 4 honest.
  const Collection c = MakeCollection(6, 12, 0.02, 3);
  std::vector<BaseMaps> bases = MakeBaseMaps(c, {0}, 0.0, 0.0, 4);
  for (int j = 1; j < 6; ++j) test::ScrambleRegion(c, &bases[0], j, 0.3, 5 + j);
  for (BaseMaps& b : MakeBaseMaps(c, {2, 4}, 0.1, 0.0, 6)) bases.push_back(std::move(b));
  Tally tally;
  CheckGreedy(c, bases, NetworkOptions(), &tally);
  EXPECT_GT(tally.accepted, 0);
  EXPECT_GT(tally.refused, 0);
  std::cout << tally.tried << " tried, " << tally.accepted << " accepted, " << tally.tied
            << " tied images\n";
}

TEST(SeedSearchTest, GeneratedCollectionWithSeveralBases) {
  int accepted = 0;
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    // 12 shapes of 30 to 28 samples, 4 bases, random errors and unmapped entries, a
    // torn base; sampled cycles on trial 1, the max rule on trial 2.
    const Collection c = MakeCollection(12, 30, 0.02, 20 + trial, /*vary_sizes=*/true);
    std::vector<BaseMaps> bases = MakeBaseMaps(c, {1}, 0.0, 0.0, 30 + trial);
    for (int j = 0; j < 12; ++j) {
      if (j != 1) test::ScrambleRegion(c, &bases[0], j, 0.25, 40 * trial + j);
    }
    for (BaseMaps& b : MakeBaseMaps(c, {4, 7, 10}, 0.05, 0.02, 50 + trial)) {
      bases.push_back(std::move(b));
    }
    NetworkOptions options;
    options.max_sampled_cycles = trial == 1 ? 60 : 1500;
    options.compare_max_neighbor_quality = trial == 2;
    options.relax_cycle_bound = true;
    Tally tally;
    CheckGreedy(c, bases, options, &tally);
    if (HasFailure()) return;
    EXPECT_EQ(tally.tried, 4 * 11 - 11);
    accepted += tally.accepted;
    std::cout << tally.tried << " tried, " << tally.accepted << " accepted, "
              << tally.tied << " tied images\n";
  }
  EXPECT_GT(accepted, 0);
}

TEST(SeedSearchTest, CriteriaOnSampledTargets) {
  // 12 shapes, 3 bases, the criteria measured on the maps into 60 / 12 = 5 of them,
  // each candidate's cycle test also on the cycles through its shape; both bounds.
  const Collection c = MakeCollection(12, 24, 0.02, 70, /*vary_sizes=*/true);
  std::vector<BaseMaps> bases = MakeBaseMaps(c, {2}, 0.0, 0.0, 71);
  for (int j = 0; j < 12; ++j) {
    if (j != 2) test::ScrambleRegion(c, &bases[0], j, 0.25, 72 + j);
  }
  for (BaseMaps& b : MakeBaseMaps(c, {5, 9}, 0.05, 0.02, 90))
    bases.push_back(std::move(b));
  for (const bool relax : {true, false}) {
    SCOPED_TRACE(relax);
    NetworkOptions options;
    options.greedy_target_budget = 60;
    options.relax_cycle_bound = relax;
    options.max_cycle_quality = relax ? 3.0 : 6.0;
    Tally tally;
    CheckGreedy(c, bases, options, &tally);
    EXPECT_EQ(tally.tried, 3 * 11 - 11);
    EXPECT_GT(tally.accepted, 0);
    EXPECT_GT(tally.refused, 0);
    std::cout << tally.tried << " tried, " << tally.accepted << " accepted, "
              << tally.tied << " tied images\n";
  }
}

TEST(ChooseTargetsTest, EveryShapeUpToTheBudgetThenASample) {
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(ChooseTargets(6, 0, 1), all);
  EXPECT_EQ(ChooseTargets(6, 36, 1), all);  // 36 / 6 = 6 targets
  EXPECT_EQ(ChooseTargets(6, 35, 1).size(), 5u);
  EXPECT_EQ(ChooseTargets(6, 1, 1).size(), 4u);  // never fewer than 4
  EXPECT_EQ(ChooseTargets(2400, 2400, 1).size(), 4u);
  EXPECT_EQ(ChooseTargets(100, 2400, 1).size(), 24u);
  EXPECT_EQ(ChooseTargets(48, 2400, 1).size(), 48u);
  EXPECT_EQ(ChooseTargets(49, 2400, 1).size(), 48u);
}

}  // namespace
}  // namespace cmaps::network_internal
