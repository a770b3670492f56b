// Fast-marching geodesics against analytic distances (sphere, plane, cylinder), exact
// answers on tiny flat meshes, bounds (chord <= geodesic <= edge-graph Dijkstra), and
// triangle soups (components, unreferenced vertices, degenerate and non-manifold faces).
#include "cmaps/shape/geodesic_distance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <vector>

#include "testing/meshes.h"

namespace cmaps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct ErrorStats {
  double mean = 0.0;
  double max = 0.0;
};

// Relative error over the vertices with a positive exact distance.
ErrorStats RelativeError(const Eigen::VectorXd& computed, const Eigen::VectorXd& exact) {
  ErrorStats stats;
  int count = 0;
  for (int v = 0; v < exact.size(); ++v) {
    if (!(exact[v] > 1e-12)) continue;
    const double e = std::abs(computed[v] - exact[v]) / exact[v];
    stats.mean += e;
    stats.max = std::max(stats.max, e);
    ++count;
  }
  stats.mean /= std::max(count, 1);
  return stats;
}

Eigen::VectorXd GreatCircle(const TriangleMesh& sphere, int source) {
  const Eigen::Vector3d s = sphere.vertices.row(source);
  Eigen::VectorXd d(sphere.num_vertices());
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    const Eigen::Vector3d p = sphere.vertices.row(v);
    d[v] = std::atan2(s.cross(p).norm(), s.dot(p));
  }
  return d;
}

Eigen::VectorXd Euclidean(const TriangleMesh& mesh, int source) {
  Eigen::VectorXd d(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    d[v] = (mesh.vertices.row(v) - mesh.vertices.row(source)).norm();
  }
  return d;
}

Eigen::VectorXd Unrolled(const TriangleMesh& cylinder, double radius, int source) {
  const Eigen::Vector3d s = cylinder.vertices.row(source);
  Eigen::VectorXd d(cylinder.num_vertices());
  for (int v = 0; v < cylinder.num_vertices(); ++v) {
    const Eigen::Vector3d p = cylinder.vertices.row(v);
    double dt = std::atan2(p.y(), p.x()) - std::atan2(s.y(), s.x());
    dt = std::remainder(dt, 2.0 * std::numbers::pi);
    d[v] = std::hypot(radius * dt, p.z() - s.z());
  }
  return d;
}

// Plain Dijkstra on the edge graph: an upper bound of the geodesic distance.
Eigen::VectorXd EdgeDijkstra(const TriangleMesh& mesh, int source) {
  std::vector<std::vector<std::pair<int, double>>> adj(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      const double l = (mesh.vertices.row(a) - mesh.vertices.row(b)).norm();
      adj[a].emplace_back(b, l);
      adj[b].emplace_back(a, l);
    }
  }
  Eigen::VectorXd d = Eigen::VectorXd::Constant(mesh.num_vertices(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  d[source] = 0.0;
  heap.emplace(0.0, source);
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (const auto& [u, l] : adj[v]) {
      if (dv + l < d[u]) {
        d[u] = dv + l;
        heap.emplace(d[u], u);
      }
    }
  }
  return d;
}

GeodesicDistance Build(const TriangleMesh& mesh, GeodesicOptions options = {}) {
  absl::StatusOr<GeodesicDistance> g = GeodesicDistance::Create(mesh, options);
  EXPECT_TRUE(g.ok()) << g.status();
  return *std::move(g);
}

struct Variant {
  const char* name;
  TriangleUpdate update;
  bool split;
};
constexpr Variant kVariants[] = {
    {"point-source + split", TriangleUpdate::kPointSource, true},
    {"point-source, no split", TriangleUpdate::kPointSource, false},
    {"planar front + split", TriangleUpdate::kPlanarFront, true},
    {"planar front, no split", TriangleUpdate::kPlanarFront, false},
};

// Mean and max relative error over a few sources, for every variant; returns the
// default variant's figures. Tolerances of the tests below: measured figures (see
// geodesic_distance.h) with a margin of about 1.5 to 2.
template <typename Exact>
ErrorStats Measure(const char* surface, const TriangleMesh& mesh,
                   const std::vector<int>& sources, Exact exact) {
  ErrorStats result;
  for (const Variant& variant : kVariants) {
    const GeodesicDistance g =
        Build(mesh, {.update = variant.update, .split_obtuse = variant.split});
    ErrorStats sum;
    for (int s : sources) {
      const int src[1] = {s};
      const ErrorStats e = RelativeError(g.DistancesFrom(src), exact(s));
      sum.mean += e.mean / sources.size();
      sum.max = std::max(sum.max, e.max);
    }
    std::printf("%-9s %5d vertices  %-24s mean rel. error %.5f%%  max %.4f%%  (%s)\n",
                surface, mesh.num_vertices(), variant.name, 100 * sum.mean, 100 * sum.max,
                g.summary().BriefReport().c_str());
    if (&variant == &kVariants[0]) result = sum;
  }
  // Edge-graph Dijkstra for comparison.
  ErrorStats dijkstra;
  for (int s : sources) {
    const ErrorStats e = RelativeError(EdgeDijkstra(mesh, s), exact(s));
    dijkstra.mean += e.mean / sources.size();
    dijkstra.max = std::max(dijkstra.max, e.max);
  }
  std::printf("%-9s %5d vertices  %-24s mean rel. error %.5f%%  max %.4f%%\n", surface,
              mesh.num_vertices(), "edge Dijkstra", 100 * dijkstra.mean,
              100 * dijkstra.max);
  return result;
}

TEST(GeodesicDistanceTest, SphereMatchesGreatCircle) {
  const TriangleMesh sphere = test::GeodesicSphere(22, 0.25);
  ASSERT_EQ(sphere.num_vertices(), 4842);
  const ErrorStats e = Measure("sphere", sphere, {0, 1234, 3000},
                               [&](int s) { return GreatCircle(sphere, s); });
  EXPECT_LT(e.mean, 0.003);
  EXPECT_LT(e.max, 0.02);
}

TEST(GeodesicDistanceTest, IrregularPlaneMatchesEuclidean) {
  const TriangleMesh plane = test::JitteredPlane(71, 1.0, 0.3);
  const ErrorStats e = Measure("plane", plane, {35 * 71 + 35, 0, 10 * 71 + 50},
                               [&](int s) { return Euclidean(plane, s); });
  EXPECT_LT(e.mean, 0.0005);
  EXPECT_LT(e.max, 0.03);
}

TEST(GeodesicDistanceTest, CylinderMatchesUnrolledDistance) {
  const double radius = 1.0;
  const TriangleMesh cylinder = test::JitteredCylinder(100, 50, radius, 3.0, 0.3);
  const ErrorStats e = Measure("cylinder", cylinder, {25 * 100 + 7, 3, 49 * 100 + 60},
                               [&](int s) { return Unrolled(cylinder, radius, s); });
  EXPECT_LT(e.mean, 0.0005);
  EXPECT_LT(e.max, 0.01);
}

// A flat, convex mesh: the exact geodesic distance is the Euclidean one. The
// point-source update reproduces it up to rounding wherever the front is causal: on a
// regular grid for every pair, on a jittered one (obtuse triangles at the boundary,
// which cannot be split) for most pairs, and closely for the rest.
TEST(GeodesicDistanceTest, TinyFlatMeshIsExact) {
  for (const double jitter : {0.0, 0.25}) {
    const TriangleMesh plane = test::JitteredPlane(7, 1.0, jitter, /*seed=*/3);
    const GeodesicDistance g = Build(plane);
    int exact_pairs = 0, pairs = 0;
    for (int s = 0; s < plane.num_vertices(); ++s) {
      const int src[1] = {s};
      const Eigen::VectorXd d = g.DistancesFrom(src);
      const Eigen::VectorXd exact = Euclidean(plane, s);
      for (int v = 0; v < plane.num_vertices(); ++v) {
        EXPECT_NEAR(d[v], exact[v], 0.02 * exact[v] + 1e-12) << s << " -> " << v;
        exact_pairs += std::abs(d[v] - exact[v]) <= 1e-12 * (1.0 + exact[v]);
        ++pairs;
      }
    }
    std::printf("7x7 plane, jitter %.2f: %d of %d pairs exact\n", jitter, exact_pairs,
                pairs);
    EXPECT_GE(exact_pairs, jitter == 0.0 ? pairs : pairs * 9 / 10);
  }
}

// Exact distance in an L-shaped domain [0,2]^2 minus (1,2]x(1,2]: straight when the
// segment stays inside, else around the reflex corner (1, 1). Behind the corner the
// front is a circle around (1, 1) with an offset, which the point-source update can
// only approximate (about 1% there; the planar-front update: 3-12%).
double LShapeDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d corner(1.0, 1.0);
  auto blocked = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    // p in the upper arm (x < 1, y > 1), q in the right arm (x > 1, y <= 1).
    if (!(p.x() < 1.0 && p.y() > 1.0 && q.x() > 1.0 && q.y() <= 1.0)) return false;
    const double y_at_1 = p.y() + (q.y() - p.y()) * (1.0 - p.x()) / (q.x() - p.x());
    return y_at_1 > 1.0;
  };
  if (blocked(a, b) || blocked(b, a)) return (a - corner).norm() + (corner - b).norm();
  return (a - b).norm();
}

TEST(GeodesicDistanceTest, LShapedDomainGoesAroundTheCorner) {
  const int n = 21;  // grid on [0, 2]^2, step 0.1
  TriangleMesh full = test::JitteredPlane(n, 2.0, 0.0, /*seed=*/5);
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < full.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += full.vertices.row(full.faces(f, k)).transpose() / 3;
    if (c.x() > 1.0 && c.y() > 1.0) continue;
    faces.push_back({full.faces(f, 0), full.faces(f, 1), full.faces(f, 2)});
  }
  std::vector<Eigen::Vector3d> verts;
  for (int v = 0; v < full.num_vertices(); ++v) verts.push_back(full.vertices.row(v));
  const TriangleMesh l_shape = test::FromLists(verts, faces);
  const GeodesicDistance g = Build(l_shape);
  const int source = 18 * n + 3;  // (0.3, 1.8), upper arm
  const int src[1] = {source};
  const Eigen::VectorXd d = g.DistancesFrom(src);
  const Eigen::Vector2d s = l_shape.vertices.row(source).head<2>();
  ErrorStats stats;
  int count = 0;
  for (int v = 0; v < l_shape.num_vertices(); ++v) {
    const Eigen::Vector2d p = l_shape.vertices.row(v).head<2>();
    if (p.x() > 1.0 + 1e-9 && p.y() > 1.0 + 1e-9) {
      EXPECT_EQ(d[v], kInf);  // in the removed square: unreferenced
      continue;
    }
    const double exact = LShapeDistance(s, p);
    if (exact == 0.0) continue;
    const double e = std::abs(d[v] - exact) / exact;
    stats.mean += e;
    stats.max = std::max(stats.max, e);
    ++count;
  }
  stats.mean /= count;
  std::printf("L-shape: mean rel. error %.5f%%, max %.4f%%\n", 100 * stats.mean,
              100 * stats.max);
  EXPECT_LT(stats.mean, 0.005);
  EXPECT_LT(stats.max, 0.02);
}

// The chord is a lower bound of any surface path, the edge-graph path an upper bound.
TEST(GeodesicDistanceTest, BetweenChordAndEdgeGraph) {
  const TriangleMesh mesh = test::DeformedSphere(10);
  const GeodesicDistance g = Build(mesh);
  for (int s : {0, 77, 500}) {
    const int src[1] = {s};
    const Eigen::VectorXd d = g.DistancesFrom(src);
    const Eigen::VectorXd upper = EdgeDijkstra(mesh, s);
    const Eigen::VectorXd lower = Euclidean(mesh, s);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      EXPECT_LE(d[v], upper[v] * (1 + 1e-12) + 1e-12) << v;
      EXPECT_GE(d[v], lower[v] * (1 - 1e-12)) << v;
    }
    // And clearly better than the edge graph on average.
    EXPECT_LT(d.sum(), 0.97 * upper.sum());
  }
}

TEST(GeodesicDistanceTest, SeveralSourcesGiveTheMinimum) {
  const TriangleMesh sphere = test::GeodesicSphere(12, 0.2);
  const GeodesicDistance g = Build(sphere);
  const int a[1] = {3}, b[1] = {400}, both[2] = {3, 400};
  const Eigen::VectorXd da = g.DistancesFrom(a), db = g.DistancesFrom(b);
  const Eigen::VectorXd d = g.DistancesFrom(both);
  const Eigen::VectorXd exact = GreatCircle(sphere, 3).cwiseMin(GreatCircle(sphere, 400));
  EXPECT_EQ(d[3], 0.0);
  EXPECT_EQ(d[400], 0.0);
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    EXPECT_NEAR(d[v], std::min(da[v], db[v]), 0.01 * exact[v] + 1e-12) << v;
  }
  EXPECT_LT(RelativeError(d, exact).mean, 0.005);
}

TEST(GeodesicDistanceTest, ComponentsAndUnreferencedVerticesAreUnreachable) {
  // Two disjoint triangles and an unreferenced vertex 6.
  const TriangleMesh mesh = test::FromLists(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {9, 9, 9}},
      {{0, 1, 2}, {3, 4, 5}});
  const GeodesicDistance g = Build(mesh);
  const int src[1] = {0};
  const Eigen::VectorXd d = g.DistancesFrom(src);
  EXPECT_DOUBLE_EQ(d[1], 1.0);
  EXPECT_DOUBLE_EQ(d[2], 1.0);
  for (int v : {3, 4, 5, 6}) EXPECT_EQ(d[v], kInf) << v;
  const int from_unreferenced[1] = {6};
  const Eigen::VectorXd d6 = g.DistancesFrom(from_unreferenced);
  EXPECT_EQ(d6[6], 0.0);
  for (int v = 0; v < 6; ++v) EXPECT_EQ(d6[v], kInf);
  // Out-of-range sources are ignored.
  const int bad[2] = {-1, 7};
  EXPECT_TRUE((g.DistancesFrom(bad).array() == kInf).all());
}

TEST(GeodesicDistanceTest, DegenerateAndNonManifoldFacesGiveNoNaN) {
  // A unit square (0,1,2,3), a zero-area face with a repeated vertex, a collinear
  // face (0, 4, 1) with 4 the midpoint of 0-1, a face on coincident points, and a
  // fin: a third face (0, 1, 5) on edge 0-1 (non-manifold).
  const TriangleMesh mesh = test::FromLists(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}, {0.5, 0, 1}, {1, 1, 0}},
      {{0, 1, 2}, {0, 2, 3}, {2, 2, 3}, {0, 4, 1}, {2, 6, 6}, {0, 1, 5}, {2, 6, 3}});
  const GeodesicDistance g = Build(mesh);
  EXPECT_EQ(g.summary().num_degenerate_faces, 4);
  for (int s = 0; s < mesh.num_vertices(); ++s) {
    const int src[1] = {s};
    const Eigen::VectorXd d = g.DistancesFrom(src);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      EXPECT_FALSE(std::isnan(d[v]));
      EXPECT_TRUE(std::isfinite(d[v])) << s << " " << v;
    }
  }
  const int src[1] = {3};
  const Eigen::VectorXd d = g.DistancesFrom(src);
  EXPECT_NEAR(d[1], std::sqrt(2.0), 1e-12);         // across the square
  EXPECT_NEAR(d[6], 1.0, 1e-12);                    // coincident with vertex 2
  EXPECT_NEAR(d[5], std::sqrt(0.25 + 4.0), 1e-12);  // straight on, unfolding the fin
}

TEST(GeodesicDistanceTest, RejectsBadMeshes) {
  TriangleMesh mesh = test::FromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}});
  EXPECT_EQ(GeodesicDistance::Create(mesh).status().code(),
            absl::StatusCode::kInvalidArgument);
  mesh.faces(0, 2) = 2;
  mesh.vertices(1, 1) = std::nan("");
  EXPECT_EQ(GeodesicDistance::Create(mesh).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(GeodesicOptions{.max_unfoldings = -1}.Validate().ok());
  EXPECT_TRUE(GeodesicOptions{}.Validate().ok());
}

TEST(GeodesicDistanceTest, ConcurrentQueriesMatchSerialOnes) {
  const TriangleMesh mesh = test::DeformedSphere(10);
  const GeodesicDistance g = Build(mesh);
  constexpr int kQueries = 16;
  std::vector<Eigen::VectorXd> serial(kQueries), parallel(kQueries);
  for (int i = 0; i < kQueries; ++i) {
    const int src[1] = {i * 31};
    serial[i] = g.DistancesFrom(src);
  }
#pragma omp parallel num_threads(2)
  {
    GeodesicDistance::Workspace ws;
#pragma omp for schedule(dynamic)
    for (int i = 0; i < kQueries; ++i) {
      const int src[1] = {i * 31};
      g.DistancesFrom(src, &parallel[i], &ws);
    }
  }
  for (int i = 0; i < kQueries; ++i) EXPECT_EQ(serial[i], parallel[i]) << i;
}

// RelaxNearest, applied for a few sources in turn, gives the minimum of their full
// distance fields and the index of the minimiser, up to the (tiny) effect of stopping
// the front: far below the discretisation error of the distances themselves.
TEST(GeodesicDistanceTest, RelaxNearestIsTheMinimumOfFullFields) {
  const TriangleMesh mesh = test::DeformedSphere(12);
  const GeodesicDistance g = Build(mesh);
  const int n = mesh.num_vertices();
  const std::vector<int> sources = {5, 900, 333, 1200, 47, 610};
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, kInf);
  std::vector<int> label(n, -1);
  GeodesicDistance::Workspace ws;
  std::vector<Eigen::VectorXd> fields;
  int total_improved = 0;
  for (int i = 0; i < static_cast<int>(sources.size()); ++i) {
    total_improved += g.RelaxNearest(sources[i], i, &nearest, &label, &ws);
    const int src[1] = {sources[i]};
    fields.push_back(g.DistancesFrom(src));
  }
  EXPECT_LT(total_improved, 3 * n);  // pruned: far fewer than 6 full solves
  int inexact = 0;
  for (int v = 0; v < n; ++v) {
    double best = kInf;
    for (const Eigen::VectorXd& f : fields) best = std::min(best, f[v]);
    EXPECT_NEAR(nearest[v], best, 5e-3 * best) << v;
    ASSERT_GE(label[v], 0);
    EXPECT_NEAR(fields[label[v]][v], best, 5e-3 * best) << v;
    if (nearest[v] != best) ++inexact;
  }
  EXPECT_LT(inexact, n / 20);
}

}  // namespace
}  // namespace cmaps
