// Farthest-point sampling: the covering guarantee checked on independently computed
// full distance fields, agreement with a brute-force FPS over a full distance matrix,
// the Voronoi by-product, candidates, and the Euclidean variant.
#include "cmaps/shape/farthest_point_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "testing/meshes.h"

namespace cmaps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<int> AllVertices(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

// dist[i][v]: full field of every vertex (a brute-force distance matrix).
std::vector<Eigen::VectorXd> FullFields(const GeodesicDistance& g,
                                        const std::vector<int>& sources) {
  std::vector<Eigen::VectorXd> fields;
  for (int s : sources) {
    const int src[1] = {s};
    fields.push_back(g.DistancesFrom(src));
  }
  return fields;
}

// Textbook FPS over a full distance matrix (rows = sources), candidates = all.
std::vector<int> BruteForceFps(const std::vector<Eigen::VectorXd>& dist, int m) {
  const int n = static_cast<int>(dist.size());
  std::vector<int> samples;
  // First: farthest from vertex 0.
  int first = 0;
  for (int v = 1; v < n; ++v) {
    if (dist[0][v] > dist[0][first] * (1 + 1e-9)) first = v;
  }
  samples.push_back(first);
  Eigen::VectorXd nearest = dist[first];
  while (static_cast<int>(samples.size()) < m) {
    int next = -1;
    for (int v = 0; v < n; ++v) {
      if (std::find(samples.begin(), samples.end(), v) != samples.end()) continue;
      if (next < 0 || nearest[v] > nearest[next] * (1 + 1e-9)) next = v;
    }
    samples.push_back(next);
    nearest = nearest.cwiseMin(dist[next]);
  }
  return samples;
}

TEST(FarthestPointSamplingTest, CoveringRadiusIsAtMostTheSmallestSampleSpacing) {
  const TriangleMesh mesh = test::DeformedSphere(14);
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  const int n = mesh.num_vertices();
  for (const int m : {2, 10, 60}) {
    const FarthestPointSamples fps =
        GeodesicFarthestPointSampling(g, AllVertices(n), {.num_samples = m}).value();
    ASSERT_EQ(static_cast<int>(fps.samples.size()), m);
    const std::vector<Eigen::VectorXd> fields = FullFields(g, fps.samples);
    double covering = 0.0, spacing = kInf;
    for (int v = 0; v < n; ++v) {
      double nearest = kInf;
      for (const Eigen::VectorXd& f : fields) nearest = std::min(nearest, f[v]);
      covering = std::max(covering, nearest);
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        if (i != j) spacing = std::min(spacing, fields[i][fps.samples[j]]);
      }
    }
    EXPECT_LE(covering, spacing * (1 + 2e-3)) << "M = " << m;
    EXPECT_NEAR(fps.covering_radius, covering, 5e-3 * covering) << "M = " << m;
  }
}

TEST(FarthestPointSamplingTest, MatchesBruteForceOnATinyMesh) {
  const TriangleMesh mesh = test::DeformedSphere(5);  // 252 vertices
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  const int n = mesh.num_vertices();
  const std::vector<Eigen::VectorXd> dist = FullFields(g, AllVertices(n));
  const int m = 40;
  const FarthestPointSamples fps =
      GeodesicFarthestPointSampling(g, AllVertices(n), {.num_samples = m}).value();
  EXPECT_EQ(fps.samples, BruteForceFps(dist, m));
  // The by-product: the nearest sample of every vertex and its distance.
  for (int v = 0; v < n; ++v) {
    double best = kInf;
    for (int s : fps.samples) best = std::min(best, dist[s][v]);
    ASSERT_GE(fps.nearest_sample[v], 0);
    EXPECT_NEAR(fps.nearest_distance[v], best, 1e-3 * best);
    EXPECT_NEAR(dist[fps.samples[fps.nearest_sample[v]]][v], best, 1e-3 * best);
  }
}

TEST(FarthestPointSamplingTest, SamplesOnlyCandidatesAndClampsM) {
  // Two components: candidates are the first sphere's vertices only.
  TriangleMesh a = test::GeodesicSphere(4), b = test::GeodesicSphere(3);
  const int na = a.num_vertices();
  TriangleMesh mesh;
  mesh.vertices.resize(na + b.num_vertices(), 3);
  mesh.vertices << a.vertices, (b.vertices.rowwise() + Eigen::RowVector3d(5, 0, 0));
  mesh.faces.resize(a.num_faces() + b.num_faces(), 3);
  mesh.faces << a.faces, (b.faces.array() + na).matrix();
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  const std::vector<int> candidates = AllVertices(na);
  const FarthestPointSamples fps =
      GeodesicFarthestPointSampling(g, candidates, {.num_samples = 100000}).value();
  ASSERT_EQ(static_cast<int>(fps.samples.size()), na);  // clamped: every candidate
  EXPECT_EQ(std::set<int>(fps.samples.begin(), fps.samples.end()).size(), na);
  for (int s : fps.samples) EXPECT_LT(s, na);
  for (int v = na; v < mesh.num_vertices(); ++v) {
    EXPECT_EQ(fps.nearest_sample[v], -1);
    EXPECT_EQ(fps.nearest_distance[v], kInf);
  }
  for (int v = 0; v < na; ++v) EXPECT_EQ(fps.nearest_distance[v], 0.0);
  // The start does not depend on the order of the candidates.
  std::vector<int> shuffled = candidates;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(7));
  EXPECT_EQ(GeodesicFarthestPointSampling(g, shuffled, {.num_samples = 20})->samples,
            GeodesicFarthestPointSampling(g, candidates, {.num_samples = 20})->samples);
}

TEST(FarthestPointSamplingTest, FirstSampleIsFarthestFromTheSmallestCandidate) {
  const TriangleMesh mesh = test::DeformedSphere(8);
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  const std::vector<int> candidates = {40, 17, 300, 301, 302, 500, 17};
  const FarthestPointSamples fps =
      GeodesicFarthestPointSampling(g, candidates, {.num_samples = 1}).value();
  const int src[1] = {17};
  const Eigen::VectorXd d = g.DistancesFrom(src);
  int expected = 17;
  for (int v : candidates) {
    if (d[v] > d[expected]) expected = v;
  }
  EXPECT_EQ(fps.samples, std::vector<int>{expected});
}

TEST(FarthestPointSamplingTest, EuclideanMatchesBruteForceAndCovers) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  Eigen::MatrixX3d points(400, 3);
  for (int i = 0; i < 400; ++i)
    points.row(i) << normal(rng), normal(rng), 0.3 * normal(rng);
  std::vector<Eigen::VectorXd> dist;
  for (int i = 0; i < 400; ++i) {
    dist.push_back((points.rowwise() - points.row(i)).rowwise().norm());
  }
  const int m = 50;
  const FarthestPointSamples fps =
      EuclideanFarthestPointSampling(points, AllVertices(400), {.num_samples = m})
          .value();
  EXPECT_EQ(fps.samples, BruteForceFps(dist, m));
  double covering = 0.0, spacing = kInf;
  for (int v = 0; v < 400; ++v) {
    double best = kInf;
    int best_i = -1;
    for (int i = 0; i < m; ++i) {
      if (dist[fps.samples[i]][v] < best) {
        best = dist[fps.samples[i]][v];
        best_i = i;
      }
    }
    EXPECT_EQ(fps.nearest_sample[v], best_i);
    EXPECT_DOUBLE_EQ(fps.nearest_distance[v], best);
    covering = std::max(covering, best);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      spacing = std::min(spacing, dist[fps.samples[i]][fps.samples[j]]);
    }
  }
  EXPECT_LE(covering, spacing);
  EXPECT_DOUBLE_EQ(fps.covering_radius, covering);
}

TEST(FarthestPointSamplingTest, RejectsBadInput) {
  const TriangleMesh mesh = test::GeodesicSphere(2);
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  const std::vector<int> none, bad = {0, 1000};
  EXPECT_FALSE(GeodesicFarthestPointSampling(g, none, {}).ok());
  EXPECT_FALSE(GeodesicFarthestPointSampling(g, bad, {}).ok());
  EXPECT_FALSE(GeodesicFarthestPointSampling(g, AllVertices(5), {.num_samples = 0}).ok());
  EXPECT_TRUE(FarthestPointSamplingOptions{}.Validate().ok());
  Eigen::MatrixX3d points = mesh.vertices;
  points(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(EuclideanFarthestPointSampling(points, AllVertices(5), {}).ok());
}

}  // namespace
}  // namespace cmaps
