// Test helpers for the network area: hand-made shapes (random points with exact
// Euclidean distances), base maps from a known ground truth with controlled errors, and a
// plain forward Dijkstra over G built directly from the map pairs (the brute force that
// the query index is checked against), and a plain reverse Dijkstra with the images of
// every shortest path (what the greedy's columns are checked against).
#ifndef CMAPS_TESTS_TESTING_NETWORK_COLLECTIONS_H_
#define CMAPS_TESTS_TESTING_NETWORK_COLLECTIONS_H_

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <vector>

#include "cmaps/maps/point_map.h"
#include "cmaps/network/network.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/joint_optimization.h"

namespace cmaps::test {

// Shape whose samples sit at `points` (M by 3), Euclidean distances.
inline Shape ShapeFromPoints(const Eigen::MatrixX3d& points) {
  Shape s;
  const int m = static_cast<int>(points.rows());
  s.samples.resize(m);
  std::iota(s.samples.begin(), s.samples.end(), 0);
  s.distances.resize(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      s.distances(a, b) = static_cast<float>((points.row(a) - points.row(b)).norm());
    }
  }
  s.max_distance = s.distances.maxCoeff();
  return s;
}

// A collection of n noisy, re-ordered copies of one random point cloud of m points:
// sample p of shape i is the point truth[i][p] of the cloud. Ground-truth maps
// S_i -> S_j: p -> inverse_j[truth[i][p]].
struct Collection {
  std::vector<Shape> shapes;
  std::vector<std::vector<int>> truth;    // truth[i][p] = cloud point
  std::vector<std::vector<int>> inverse;  // inverse[i][cloud point] = p
  int TrueImage(int i, int p, int j) const { return inverse[j][truth[i][p]]; }
};

inline Collection MakeCollection(int n, int m, double noise, uint64_t seed,
                                 bool vary_sizes = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Collection c;
  int cloud_size = m;
  Eigen::MatrixX3d cloud(cloud_size, 3);
  for (int p = 0; p < cloud_size; ++p) {
    for (int d = 0; d < 3; ++d) cloud(p, d) = unit(rng);
  }
  for (int i = 0; i < n; ++i) {
    const int mi = vary_sizes ? m - static_cast<int>(rng() % 3) : m;
    std::vector<int> points(cloud_size);
    std::iota(points.begin(), points.end(), 0);
    std::shuffle(points.begin(), points.end(), rng);
    points.resize(mi);
    Eigen::MatrixX3d x(mi, 3);
    for (int p = 0; p < mi; ++p) {
      for (int d = 0; d < 3; ++d) x(p, d) = cloud(points[p], d) + noise * gauss(rng);
    }
    c.shapes.push_back(ShapeFromPoints(x));
    std::vector<int> inv(cloud_size, -1);
    for (int p = 0; p < mi; ++p) inv[points[p]] = p;
    c.truth.push_back(points);
    c.inverse.push_back(inv);
  }
  return c;
}

// Ground-truth image, or the nearest sample of S_j to the true point when S_j lacks it.
inline int MapPoint(const Collection& c, int i, int p, int j) {
  const int t = c.TrueImage(i, p, j);
  if (t >= 0) return t;
  return 0;
}

// X_bj and Y_jb for every base: ground truth with a fraction `error` of entries replaced
// by a random sample, and a fraction `unmapped` set to kUnmapped.
inline std::vector<BaseMaps> MakeBaseMaps(const Collection& c,
                                          const std::vector<int>& bases, double error,
                                          double unmapped, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = static_cast<int>(c.shapes.size());
  auto perturb = [&](int truth, int target_size) {
    const double r = unit(rng);
    if (r < unmapped) return kUnmapped;
    if (r < unmapped + error) return static_cast<int>(rng() % target_size);
    return truth;
  };
  std::vector<BaseMaps> result;
  for (int b : bases) {
    BaseMaps maps;
    maps.base = b;
    maps.x.resize(n);
    maps.y.resize(n);
    for (int j = 0; j < n; ++j) {
      if (j == b) continue;
      const int mb = c.shapes[b].num_samples(), mj = c.shapes[j].num_samples();
      for (int u = 0; u < mb; ++u) maps.x[j].push_back(perturb(MapPoint(c, b, u, j), mj));
      for (int s = 0; s < mj; ++s) maps.y[j].push_back(perturb(MapPoint(c, j, s, b), mb));
    }
    result.push_back(std::move(maps));
  }
  return result;
}

// Replaces X_bj on the `fraction` of base samples nearest to a random centre by a
// permutation of their images, with Y_jb its exact inverse there: a pair that looks
// perfect to align_2 (Sec. 5.1) but tears neighbourhoods apart. Needs X_bj and Y_jb to
// be exact inverses on that region beforehand (error 0).
inline void ScrambleRegion(const Collection& c, BaseMaps* maps, int j, double fraction,
                           uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Shape& base = c.shapes[maps->base];
  const int mb = base.num_samples();
  const int centre = static_cast<int>(rng() % mb);
  std::vector<int> region(mb);
  std::iota(region.begin(), region.end(), 0);
  std::sort(region.begin(), region.end(), [&](int a, int b) {
    return base.distances(centre, a) < base.distances(centre, b);
  });
  region.resize(std::max(2, static_cast<int>(fraction * mb)));
  std::vector<int> images;
  for (int u : region) images.push_back(maps->x[j][u]);
  std::vector<int> shuffled = images;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (size_t k = 0; k < region.size(); ++k) {
    maps->x[j][region[k]] = shuffled[k];
    if (shuffled[k] != kUnmapped) maps->y[j][shuffled[k]] = region[k];
  }
}

// Forward graph of G from the map pairs, parallel edges kept (the lightest wins).
struct BruteGraph {
  std::vector<int> offset;
  std::vector<int> shape_of;
  std::vector<std::vector<std::pair<int, double>>> out;

  explicit BruteGraph(const Network& network) {
    const int n = network.num_shapes();
    offset.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + network.num_samples(i);
    out.resize(offset[n]);
    for (int i = 0; i < n; ++i) {
      for (int s = offset[i]; s < offset[i + 1]; ++s) shape_of.push_back(i);
    }
    for (const SeedPair& p : network.seed()) {
      for (size_t u = 0; u < p.x.size(); ++u) {
        if (p.x[u] == kUnmapped) continue;
        out[offset[p.base] + u].push_back({offset[p.shape] + p.x[u], p.x_weights[u]});
      }
      for (size_t s = 0; s < p.y.size(); ++s) {
        if (p.y[s] == kUnmapped) continue;
        out[offset[p.shape] + s].push_back({offset[p.base] + p.y[s], p.y_weights[s]});
      }
    }
  }
  // Lightest edge a -> b, or +inf.
  double Weight(int a, int b) const {
    double w = std::numeric_limits<double>::infinity();
    for (const auto& [to, weight] : out[a]) {
      if (to == b) w = std::min(w, weight);
    }
    return w;
  }
  std::vector<double> Dijkstra(int source) const {
    std::vector<double> d(out.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    d[source] = 0.0;
    heap.push({0.0, source});
    while (!heap.empty()) {
      auto [dv, v] = heap.top();
      heap.pop();
      if (dv > d[v]) continue;
      for (const auto& [to, w] : out[v]) {
        if (dv + w < d[to]) {
          d[to] = dv + w;
          heap.push({d[to], to});
        }
      }
    }
    return d;
  }
};

// Reverse Dijkstra over every vertex of G from the samples of S_j, in float as G's
// weights are (what the greedy's columns compute), and for every vertex the set of images
// of all its shortest paths (more than one at a tie).
struct ReverseReference {
  std::vector<float> distance;
  std::vector<std::set<int>> images;
};

inline ReverseReference ReverseDijkstra(const VertexLayout& layout,
                                        const std::vector<GraphEdge>& edges, int j) {
  const int nv = layout.num_vertices();
  std::vector<std::vector<std::pair<int, float>>> in(nv), out(nv);
  for (const GraphEdge& e : edges) {
    in[e.to].push_back({e.from, e.weight});
    out[e.from].push_back({e.to, e.weight});
  }
  ReverseReference r;
  r.distance.assign(nv, std::numeric_limits<float>::infinity());
  r.images.resize(nv);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s = 0; s < layout.num_samples(j); ++s) {
    r.distance[layout.vertex(j, s)] = 0.0f;
    heap.push({0.0f, layout.vertex(j, s)});
  }
  std::vector<int> settled;
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > r.distance[v]) continue;
    settled.push_back(v);
    for (const auto& [from, w] : in[v]) {
      if (d + w < r.distance[from]) {
        r.distance[from] = d + w;
        heap.push({r.distance[from], from});
      }
    }
  }
  // In settling order every optimal successor comes first (weights > 0).
  for (int v : settled) {
    if (layout.shape_of(v) == j) {
      r.images[v] = {v - layout.offset(j)};
      continue;
    }
    for (const auto& [to, w] : out[v]) {
      if (r.distance[to] + w == r.distance[v]) {
        r.images[v].insert(r.images[to].begin(), r.images[to].end());
      }
    }
  }
  return r;
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_NETWORK_COLLECTIONS_H_
