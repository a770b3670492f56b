// BuildNetwork (Sec. 5): eq 14 weights of every map pair of M_B, the spanning tree of
// Sec. 5.1 and the greedy augmentation of Sec. 5.3, then the query index.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <numeric>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/network/edge_weights.h"
#include "cmaps/network/network.h"
#include "cmaps/shape/shape.h"
#include "network/internal/seed_search.h"

namespace cmaps {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

absl::Status CheckInputs(std::span<const Shape> shapes,
                         const std::vector<BaseMaps>& bases, double sigma) {
  const int n = static_cast<int>(shapes.size());
  if (n == 0) return absl::InvalidArgumentError("no shape");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    return absl::InvalidArgumentError("sigma must be finite and > 0");
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::MatrixXf& d = shapes[i].distances;
    if (d.rows() < 1 || d.rows() != d.cols() || d.rows() != shapes[i].num_samples()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "shape ", i, ": distances must be M x M with M = ", shapes[i].num_samples(),
          " >= 1 samples"));
    }
  }
  if (bases.empty()) return absl::InvalidArgumentError("no base shape");
  std::vector<char> seen(n, 0);
  for (const BaseMaps& b : bases) {
    if (b.base < 0 || b.base >= n) {
      return absl::InvalidArgumentError(absl::StrCat("base ", b.base, " out of range"));
    }
    if (seen[b.base]++) {
      return absl::InvalidArgumentError(absl::StrCat("base ", b.base, " given twice"));
    }
    if (static_cast<int>(b.x.size()) != n || static_cast<int>(b.y.size()) != n) {
      return absl::InvalidArgumentError(
          absl::StrCat("base ", b.base, ": x and y need one map per shape"));
    }
    for (int j = 0; j < n; ++j) {
      if (j == b.base) continue;
      if (b.x[j].size() != shapes[b.base].samples.size() ||
          b.y[j].size() != shapes[j].samples.size()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "base ", b.base, ": X/Y maps with shape ", j, " have the wrong size"));
      }
    }
  }
  return absl::OkStatus();
}

// align_2(X_bj, Y_jb) with the identity (Sec. 5.1): base samples that come back within r.
int AlignCount(const Eigen::MatrixXf& db, const PointMap& x, const PointMap& y,
               double r) {
  int count = 0;
  for (int u = 0; u < static_cast<int>(x.size()); ++u) {
    if (x[u] == kUnmapped) continue;
    const int back = y[x[u]];
    if (back != kUnmapped && db(u, back) <= r) ++count;
  }
  return count;
}

std::vector<GraphEdge> PairEdges(const VertexLayout& layout, const SeedPair& p) {
  std::vector<GraphEdge> edges;
  edges.reserve(p.x.size() + p.y.size());
  for (size_t u = 0; u < p.x.size(); ++u) {
    if (p.x[u] == kUnmapped) continue;
    edges.push_back({layout.vertex(p.base, static_cast<int>(u)),
                     layout.vertex(p.shape, p.x[u]), p.x_weights[u]});
  }
  for (size_t s = 0; s < p.y.size(); ++s) {
    if (p.y[s] == kUnmapped) continue;
    edges.push_back({layout.vertex(p.shape, static_cast<int>(s)),
                     layout.vertex(p.base, p.y[s]), p.y_weights[s]});
  }
  return edges;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Every pair (b, j) of M_B, j != b, in base order then shape order, without weights.
std::vector<SeedPair> MakePairs(const std::vector<BaseMaps>& bases, int n) {
  std::vector<SeedPair> pairs;
  for (const BaseMaps& b : bases) {
    for (int j = 0; j < n; ++j) {
      if (j == b.base) continue;
      SeedPair p;
      p.base = b.base;
      p.shape = j;
      p.x = b.x[j];
      p.y = b.y[j];
      pairs.push_back(std::move(p));
    }
  }
  return pairs;
}

// Eq 14's N(s) of every shape, from the cache when it holds them.
const std::vector<KnnGraph>& EdgeGraphs(std::span<const Shape> shapes,
                                        const NetworkOptions& options,
                                        NetworkCache& cache) {
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(cache.knn.size()) != n ||
      cache.edge_neighbors != options.edge_neighbors) {
    cache.knn.assign(n, KnnGraph());
    cache.edge_neighbors = options.edge_neighbors;
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i)
      cache.knn[i] = KnnGraph(shapes[i].distances, options.edge_neighbors);
  }
  return cache.knn;
}

// The cached pair with p's base, shape and maps, or nullptr.
const SeedPair* FindWeighed(const NetworkCache& cache, const SeedPair& p) {
  const auto it =
      std::lower_bound(cache.weighed.begin(), cache.weighed.end(), p,
                       [](const SeedPair& a, const SeedPair& b) {
                         return std::tie(a.base, a.shape) < std::tie(b.base, b.shape);
                       });
  if (it == cache.weighed.end() || it->base != p.base || it->shape != p.shape ||
      it->x != p.x || it->y != p.y) {
    return nullptr;
  }
  return &*it;
}

// Eq 14 weights of the edges of every pair and its 1 / align_2 weight (Sec. 5.1), in
// parallel over pairs; pairs found in the cache are copied from it. Fails naming the
// first pair whose weights cannot be computed. Returns how many pairs were reused.
absl::StatusOr<int> WeighPairs(std::span<const Shape> shapes, double sigma,
                               const NetworkOptions& options, NetworkCache& cache,
                               std::vector<SeedPair>& pairs) {
  if (cache.sigma != sigma || cache.hop_cost != options.hop_cost ||
      cache.alignment_radius_sigmas != options.alignment_radius_sigmas) {
    cache.weighed.clear();
    cache.sigma = sigma;
    cache.hop_cost = options.hop_cost;
    cache.alignment_radius_sigmas = options.alignment_radius_sigmas;
  }
  const std::vector<KnnGraph>& knn = EdgeGraphs(shapes, options, cache);
  std::vector<absl::Status> status(pairs.size());
  std::vector<char> reused(pairs.size(), 0);
  const double radius = options.alignment_radius_sigmas * sigma;
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < pairs.size(); ++k) {
    SeedPair& p = pairs[k];
    if (const SeedPair* known = FindWeighed(cache, p)) {
      p.x_weights = known->x_weights;
      p.y_weights = known->y_weights;
      p.align_weight = known->align_weight;
      reused[k] = 1;
      continue;
    }
    const Shape& sb = shapes[p.base];
    const Shape& sj = shapes[p.shape];
    absl::StatusOr<std::vector<float>> xw =
        MapEdgeWeights(sb.distances, knn[p.base], sj.distances, p.x, options.hop_cost);
    absl::StatusOr<std::vector<float>> yw =
        MapEdgeWeights(sj.distances, knn[p.shape], sb.distances, p.y, options.hop_cost);
    if (!xw.ok() || !yw.ok()) {
      status[k] = !xw.ok() ? xw.status() : yw.status();
      continue;
    }
    p.x_weights = *std::move(xw);
    p.y_weights = *std::move(yw);
    const int align = AlignCount(sb.distances, p.x, p.y, radius);
    p.align_weight = align > 0 ? 1.0 / align : std::numeric_limits<double>::infinity();
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!status[k].ok()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "pair (", pairs[k].base, ", ", pairs[k].shape, "): ", status[k].message()));
    }
  }
  cache.weighed = pairs;  // MakePairs' order: by base, then shape
  std::sort(cache.weighed.begin(), cache.weighed.end(),
            [](const SeedPair& a, const SeedPair& b) {
              return std::tie(a.base, a.shape) < std::tie(b.base, b.shape);
            });
  return static_cast<int>(std::count(reused.begin(), reused.end(), 1));
}

// The pairs in increasing weight, ties by (base, shape): the order of Kruskal's tree
// and of the greedy's candidates.
std::vector<int> WeightOrder(const std::vector<SeedPair>& pairs) {
  std::vector<int> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const SeedPair& x = pairs[a];
    const SeedPair& y = pairs[b];
    if (x.align_weight != y.align_weight) return x.align_weight < y.align_weight;
    return std::tie(x.base, x.shape) < std::tie(y.base, y.shape);
  });
  return order;
}

struct SpanningTree {
  std::vector<GraphEdge> edges;  // of the tree pairs, in weight order
  std::vector<int> candidates;   // the other pairs, in weight order
};

// Sec. 5.1: minimum spanning tree of M_B (Kruskal over `order`); marks its pairs
// in_tree.
SpanningTree BuildSpanningTree(const VertexLayout& layout, const std::vector<int>& order,
                               int n, std::vector<SeedPair>& pairs) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  SpanningTree tree;
  for (int k : order) {
    const int a = Find(parent, pairs[k].base), b = Find(parent, pairs[k].shape);
    if (a != b) {
      parent[a] = b;
      pairs[k].in_tree = true;
      const std::vector<GraphEdge> e = PairEdges(layout, pairs[k]);
      tree.edges.insert(tree.edges.end(), e.begin(), e.end());
    } else {
      tree.candidates.push_back(k);
    }
  }
  return tree;
}

// Sec. 5.3: tries the candidates in order on top of the tree; returns, per pair, 1 when
// the greedy accepted it. Fills the greedy fields of `sum`.
std::vector<char> Augment(std::span<const Shape> shapes, const VertexLayout& layout,
                          double sigma, const NetworkOptions& options,
                          const std::vector<SeedPair>& pairs, const SpanningTree& tree,
                          NetworkSummary& sum) {
  std::vector<char> accepted(pairs.size(), 0);
  if (!options.augment || tree.candidates.empty()) return accepted;
  network_internal::SeedSearch search(shapes, layout, sigma, options);
  search.Start(tree.edges);
  sum.cycle_before = search.criteria().cycle;
  sum.neighbor_before = search.criteria().neighbor;
  sum.sampled_two_cycles = search.num_two_cycles();
  sum.sampled_three_cycles = search.num_three_cycles();
  sum.cycles_sampled = search.cycles_sampled();
  const std::clock_t loop_start = std::clock();
  for (int k : tree.candidates) {
    if (options.max_candidates >= 0 &&
        sum.candidates_considered >= options.max_candidates) {
      break;
    }
    ++sum.candidates_considered;
    switch (search.Try(PairEdges(layout, pairs[k]), pairs[k].shape)) {
      case network_internal::SeedSearch::Outcome::kAccepted:
        accepted[k] = 1;
        ++sum.candidates_accepted;
        break;
      case network_internal::SeedSearch::Outcome::kRefusedCycle:
        ++sum.rejected_by_cycle;
        break;
      case network_internal::SeedSearch::Outcome::kRefusedNeighbor:
        ++sum.rejected_by_neighbor;
        break;
    }
  }
  sum.greedy_cpu_seconds =
      static_cast<double>(std::clock() - loop_start) / CLOCKS_PER_SEC;
  sum.cycle_after = search.criteria().cycle;
  sum.neighbor_after = search.criteria().neighbor;
  sum.greedy_bytes = search.MemoryBytes();
  return accepted;
}

// M_seed: the tree pairs and the accepted ones, in weight order.
std::vector<SeedPair> TakeSeed(std::vector<SeedPair>& pairs,
                               const std::vector<int>& order,
                               const std::vector<char>& accepted) {
  std::vector<SeedPair> seed;
  for (int k : order) {
    if (pairs[k].in_tree || accepted[k]) seed.push_back(std::move(pairs[k]));
  }
  return seed;
}

}  // namespace

size_t NetworkCache::MemoryBytes() const {
  size_t bytes = 0;
  for (const KnnGraph& g : knn) bytes += static_cast<size_t>(g.num_edges()) * sizeof(int);
  for (const SeedPair& p : weighed) {
    bytes += (p.x.size() + p.y.size()) * sizeof(int) +
             (p.x_weights.size() + p.y_weights.size()) * sizeof(float);
  }
  return bytes;
}

absl::StatusOr<Network> BuildNetwork(std::span<const Shape> shapes,
                                     const std::vector<BaseMaps>& bases, double sigma,
                                     const NetworkOptions& options,
                                     NetworkSummary* summary, NetworkCache* cache) {
  const Clock::time_point start = Clock::now();
  const std::clock_t cpu_start = std::clock();
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_RETURN_IF_ERROR(CheckInputs(shapes, bases, sigma));
  const int n = static_cast<int>(shapes.size());
  NetworkSummary local;
  NetworkSummary& sum = summary != nullptr ? *summary : local;
  sum = NetworkSummary();
  sum.num_shapes = n;
  sum.num_bases = static_cast<int>(bases.size());

  std::vector<int> counts = SampleCounts(shapes), base_ids;
  for (const BaseMaps& b : bases) base_ids.push_back(b.base);
  CMAPS_ASSIGN_OR_RETURN(const VertexLayout layout,
                         VertexLayout::Create(counts, base_ids));

  std::vector<SeedPair> pairs = MakePairs(bases, n);
  sum.num_pairs = static_cast<int>(pairs.size());
  NetworkCache local_cache;
  CMAPS_ASSIGN_OR_RETURN(
      sum.pairs_reused,
      WeighPairs(shapes, sigma, options, cache != nullptr ? *cache : local_cache, pairs));
  sum.weights_seconds = Since(start);

  const std::vector<int> order = WeightOrder(pairs);
  const SpanningTree tree = BuildSpanningTree(layout, order, n, pairs);
  sum.tree_pairs = static_cast<int>(pairs.size() - tree.candidates.size());

  const Clock::time_point greedy_start = Clock::now();
  const std::vector<char> accepted =
      Augment(shapes, layout, sigma, options, pairs, tree, sum);
  sum.greedy_seconds = Since(greedy_start);

  const Clock::time_point index_start = Clock::now();
  CMAPS_ASSIGN_OR_RETURN(Network network,
                         Network::Create(std::move(counts), std::move(base_ids),
                                         TakeSeed(pairs, order, accepted)));
  sum.index_seconds = Since(index_start);
  sum.network_bytes = network.MemoryBytes();
  sum.total_seconds = Since(start);
  sum.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return network;
}

}  // namespace cmaps
