// KnnGraph against a brute-force full sort of every row.
#include "cmaps/shape/knn_graph.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace cmaps {
namespace {

std::vector<int> BruteForceNeighbors(const Eigen::MatrixXf& d, int s, int k) {
  std::vector<int> ids;
  for (int t = 0; t < d.rows(); ++t) {
    if (t != s) ids.push_back(t);
  }
  std::stable_sort(ids.begin(), ids.end(),
                   [&](int a, int b) { return d(s, a) < d(s, b); });
  ids.resize(k);
  return ids;
}

TEST(KnnGraphTest, MatchesFullSort) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  const int m = 120;
  Eigen::MatrixXf points(m, 3);
  for (int i = 0; i < m; ++i) points.row(i) << uni(rng), uni(rng), uni(rng);
  Eigen::MatrixXf d(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) d(i, j) = (points.row(i) - points.row(j)).norm();
  }
  for (const int k : {1, 6, 18, 32}) {
    const KnnGraph graph(d, k);
    EXPECT_EQ(graph.num_points(), m);
    EXPECT_EQ(graph.k(), k);
    EXPECT_EQ(graph.num_edges(), m * k);
    for (int s = 0; s < m; ++s) {
      const std::span<const int> n = graph.neighbors(s);
      EXPECT_EQ(std::vector<int>(n.begin(), n.end()), BruteForceNeighbors(d, s, k));
    }
  }
}

TEST(KnnGraphTest, TiesGoToTheSmallerIdAndKIsClamped) {
  // Every distance is 1: neighbours are the other ids in increasing order.
  Eigen::MatrixXf d = Eigen::MatrixXf::Ones(5, 5);
  d.diagonal().setZero();
  const KnnGraph graph(d, 10);
  EXPECT_EQ(graph.k(), 4);
  for (int s = 0; s < 5; ++s) {
    std::vector<int> expected;
    for (int t = 0; t < 5; ++t) {
      if (t != s) expected.push_back(t);
    }
    const std::span<const int> n = graph.neighbors(s);
    EXPECT_EQ(std::vector<int>(n.begin(), n.end()), expected);
  }
  EXPECT_EQ(KnnGraph(d, -3).k(), 0);
}

TEST(KnnGraphTest, NaNSortsLastAndBadShapesGiveAnEmptyGraph) {
  Eigen::MatrixXf d(4, 4);
  d << 0, 1, 2, 3,  //
      1, 0, 5, 6,   //
      2, 5, 0, 7,   //
      3, 6, 7, 0;
  d(0, 1) = std::numeric_limits<float>::quiet_NaN();
  const KnnGraph graph(d, 2);
  const std::span<const int> n = graph.neighbors(0);
  EXPECT_EQ(std::vector<int>(n.begin(), n.end()), (std::vector<int>{2, 3}));
  EXPECT_EQ(KnnGraph(Eigen::MatrixXf(3, 4), 2).num_points(), 0);
  EXPECT_EQ(KnnGraph(Eigen::MatrixXf(), 2).num_points(), 0);
  const KnnGraph single(Eigen::MatrixXf::Zero(1, 1), 5);
  EXPECT_EQ(single.num_points(), 1);
  EXPECT_EQ(single.k(), 0);
  EXPECT_TRUE(single.neighbors(0).empty());
}

}  // namespace
}  // namespace cmaps
