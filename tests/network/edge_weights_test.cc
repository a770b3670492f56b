// Eq 14 edge weights against a direct evaluation of the formula, and exact cases.
#include "cmaps/network/edge_weights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "testing/network_collections.h"

namespace cmaps {
namespace {

using test::MakeCollection;

// The formula written out: {s} plus its k nearest samples (ties by id), all unordered
// pairs with both images mapped, mean |d_S - d_T|, plus hop_cost.
double DirectWeight(const Eigen::MatrixXf& ds, const Eigen::MatrixXf& dt,
                    const PointMap& map, int s, int k, double hop_cost) {
  if (map[s] == kUnmapped) return INFINITY;
  const int m = static_cast<int>(ds.rows());
  std::vector<int> others;
  for (int t = 0; t < m; ++t) {
    if (t != s) others.push_back(t);
  }
  std::sort(others.begin(), others.end(), [&](int a, int b) {
    return ds(s, a) != ds(s, b) ? ds(s, a) < ds(s, b) : a < b;
  });
  others.resize(std::min<size_t>(k, others.size()));
  std::vector<int> hood = {s};
  for (int t : others) {
    if (map[t] != kUnmapped) hood.push_back(t);
  }
  double sum = 0.0;
  int pairs = 0;
  for (size_t a = 0; a < hood.size(); ++a) {
    for (size_t b = a + 1; b < hood.size(); ++b) {
      sum += std::abs(ds(hood[a], hood[b]) - dt(map[hood[a]], map[hood[b]]));
      ++pairs;
    }
  }
  return (pairs > 0 ? sum / pairs : dt.maxCoeff()) + hop_cost;
}

TEST(EdgeWeightsTest, MatchesTheFormula) {
  const auto c = MakeCollection(2, 40, 0.05, 3);
  std::mt19937_64 rng(11);
  for (int k : {1, 5, 32, 100}) {
    PointMap map(40);
    for (int s = 0; s < 40; ++s) {
      map[s] = rng() % 5 == 0 ? kUnmapped : static_cast<int>(rng() % 40);
    }
    const KnnGraph knn(c.shapes[0].distances, k);
    absl::StatusOr<std::vector<float>> w =
        MapEdgeWeights(c.shapes[0].distances, knn, c.shapes[1].distances, map, 1e-3);
    ASSERT_TRUE(w.ok()) << w.status();
    for (int s = 0; s < 40; ++s) {
      const double want =
          DirectWeight(c.shapes[0].distances, c.shapes[1].distances, map, s, k, 1e-3);
      if (std::isinf(want)) {
        EXPECT_TRUE(std::isinf((*w)[s]));
      } else {
        EXPECT_NEAR((*w)[s], want, 1e-5 * (1 + want)) << "k=" << k << " s=" << s;
      }
    }
  }
}

TEST(EdgeWeightsTest, IsometryCostsOnlyTheHop) {
  // A rigid copy: every distance is preserved, so the distortion is exactly zero.
  const auto c = MakeCollection(1, 30, 0.0, 5);
  PointMap identity(30);
  std::iota(identity.begin(), identity.end(), 0);
  const KnnGraph knn(c.shapes[0].distances, 32);
  absl::StatusOr<std::vector<float>> w =
      MapEdgeWeights(c.shapes[0].distances, knn, c.shapes[0].distances, identity, 2.5e-4);
  ASSERT_TRUE(w.ok());
  for (float x : *w) EXPECT_FLOAT_EQ(x, 2.5e-4f);
}

TEST(EdgeWeightsTest, DependsOnTheHeadOfTheEdge) {
  // Points on a line 0, 1, 2, 3: moving only the image of s changes omega(s, .).
  Eigen::MatrixXf d(4, 4);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) d(a, b) = std::abs(a - b);
  }
  const KnnGraph knn(d, 1);  // N(0) = {1}
  absl::StatusOr<std::vector<float>> good = MapEdgeWeights(d, knn, d, {0, 1, 2, 3}, 0.0);
  absl::StatusOr<std::vector<float>> bad = MapEdgeWeights(d, knn, d, {3, 1, 2, 3}, 0.0);
  ASSERT_TRUE(good.ok() && bad.ok());
  EXPECT_FLOAT_EQ((*good)[0], 0.0f);
  EXPECT_FLOAT_EQ((*bad)[0], 1.0f);  // |d(0,1) - d(3,1)| = |1 - 2|
}

TEST(EdgeWeightsTest, RejectsInputsThatDoNotFit) {
  Eigen::MatrixXf d = Eigen::MatrixXf::Zero(3, 3);
  const KnnGraph knn(d, 2);
  EXPECT_FALSE(MapEdgeWeights(d, knn, d, {0, 1}, 0.0).ok());
  EXPECT_FALSE(MapEdgeWeights(d, knn, d, {0, 1, 3}, 0.0).ok());
  EXPECT_FALSE(MapEdgeWeights(d, knn, d, {0, 1, -2}, 0.0).ok());
  EXPECT_FALSE(MapEdgeWeights(d, knn, d, {0, 1, 2}, -1.0).ok());
  EXPECT_FALSE(
      MapEdgeWeights(d, KnnGraph(Eigen::MatrixXf::Zero(2, 2), 1), d, {0, 1, 2}, 0.0)
          .ok());
  EXPECT_TRUE(MapEdgeWeights(d, knn, d, {0, kUnmapped, 2}, 0.0).ok());
}

}  // namespace
}  // namespace cmaps
