// The pruned nearest-neighbour search against an independent double-precision loop
// over all points, and against the brute-force kernel: on points near a surface-like
// set with a decaying spectrum (where it must prune) and on plain random data, exact
// ties and duplicates, empty, tiny and non-finite inputs, 1 to 3 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "initial/internal/nearest_rows.h"
#include "testing/nearest_rows_reference.h"

namespace cmaps::internal {
namespace {

using test::BruteForceNearest;
using test::RowDistance;

// Points of a spectral-like embedding: dimension d of a point at (u, v) on a torus is
// cos or sin of a frequency growing with d, scaled by 1 / (1 + d / 8) (a decaying
// spectrum), plus a little noise.
RowMatrixXf Embedded(int rows, int cols, std::mt19937& random, double noise) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::normal_distribution<double> normal(0.0, noise);
  RowMatrixXf m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const double u = angle(random), v = angle(random);
    for (int d = 0; d < cols; ++d) {
      const int a = 1 + d / 12, b = d % 4;
      const double phase = (d % 2 == 0) ? a * u + b * v : a * v - b * u;
      const double value = ((d / 2) % 2 == 0 ? std::cos(phase) : std::sin(phase));
      m(r, d) = static_cast<float>(value / (1.0 + d / 8.0) + normal(random));
    }
  }
  return m;
}

// Every answer is NearestRowsFloat's, and a true nearest row but for float near ties:
// where it is not the double-precision argmin, the distances differ by < 1e-5
// relative (to the scale of the scores, |q|^2 + |y|^2).
void ExpectExact(const RowMatrixXf& queries, const RowMatrixXf& points,
                 const std::vector<int>& found, const char* what) {
  const int m = static_cast<int>(queries.rows()), n = static_cast<int>(points.rows());
  ASSERT_EQ(static_cast<int>(found.size()), m) << what;
  EXPECT_EQ(found, NearestRowsFloat(queries, points)) << what;
  int exact = 0;
  for (int q = 0; q < m; ++q) {
    ASSERT_GE(found[q], 0) << what;
    ASSERT_LT(found[q], n) << what;
    const int best = BruteForceNearest(queries, q, points);
    const double best_distance = RowDistance(queries, q, points, best);
    exact += found[q] == best;
    if (found[q] != best) {
      const double scale = queries.row(q).squaredNorm() + points.row(best).squaredNorm();
      EXPECT_LT(RowDistance(queries, q, points, found[q]) - best_distance, 1e-5 * scale)
          << what << ", query " << q;
    }
  }
  EXPECT_GE(exact, m - 1 - m / 100) << what;
}

TEST(PrunedNearestRowsTest, MatchesBruteForceOnADecayingSpectrumAndPrunes) {
  std::mt19937 random(11);
  for (const auto& [m, n, k] : {std::tuple{1, 33, 1},
                                {5, 40, 3},
                                {130, 257, 20},
                                {700, 1500, 100},
                                {1001, 2000, 37}}) {
    const RowMatrixXf points = Embedded(n, k, random, 0.01);
    const RowMatrixXf queries = Embedded(m, k, random, 0.05);
    PrunedSearchStats stats;
    const std::vector<int> found = NearestRowsPruned(queries, points, 1, &stats);
    ExpectExact(queries, points, found, "embedded");
    EXPECT_EQ(stats.clusters, (n + 31) / 32);
    EXPECT_EQ(stats.pairs, (m + 3) / 4 * stats.clusters);
    EXPECT_LE(stats.pairs_evaluated, stats.pairs);
    if (n >= 1500) {
      // Points near a 2-dimensional set: most clusters are never looked at.
      EXPECT_LT(stats.pairs_evaluated, stats.pairs / 2) << n;
      printf("%d x %d x %d: %lld of %lld evaluated, %lld panels finished\n", m, n, k,
             (long long)stats.pairs_evaluated, (long long)stats.pairs,
             (long long)stats.panels_finished);
    }
  }
}

TEST(PrunedNearestRowsTest, MatchesBruteForceOnPlainRandomData) {
  std::mt19937 random(3);
  for (const auto& [m, n, k] : {std::tuple{3, 50, 2}, {64, 100, 20}, {201, 999, 45}}) {
    const RowMatrixXf queries = test::RandomRows(m, k, random);
    const RowMatrixXf points = test::RandomRows(n, k, random);
    ExpectExact(queries, points, NearestRowsPruned(queries, points), "random");
  }
}

TEST(PrunedNearestRowsTest, TiesAndDuplicatesGiveTheFirstIndex) {
  std::mt19937 random(5);
  RowMatrixXf points = Embedded(300, 30, random, 0.01);
  // Copies of one point at indices far apart (different clusters after the split).
  for (const int copy : {41, 150, 250, 299}) points.row(copy) = points.row(40);
  RowMatrixXf queries = Embedded(517, 30, random, 0.05);
  queries.row(7) = points.row(40);
  queries.row(8) = points.row(299);
  const std::vector<int> found = NearestRowsPruned(queries, points);
  EXPECT_EQ(found[7], 40);
  EXPECT_EQ(found[8], 40);
  ExpectExact(queries, points, found, "duplicates");
  // Every point the same: index 0 for every query.
  const RowMatrixXf same = RowMatrixXf::Constant(100, 6, 0.5f);
  const RowMatrixXf few = test::RandomRows(9, 6, random);
  EXPECT_EQ(NearestRowsPruned(few, same), std::vector<int>(9, 0));
  // Two groups of equal points: the first index of the nearer group.
  RowMatrixXf pairs(80, 6);
  for (int t = 0; t < 80; ++t)
    pairs.row(t) = RowMatrixXf::Constant(1, 6, t % 2 ? 1.f : -1.f);
  const RowMatrixXf near_plus = RowMatrixXf::Constant(1, 6, 0.9f);
  EXPECT_EQ(NearestRowsPruned(near_plus, pairs), std::vector<int>{1});
}

TEST(PrunedNearestRowsTest, ThreadsDoNotChangeTheAnswer) {
  std::mt19937 random(7);
  const RowMatrixXf points = Embedded(3000, 64, random, 0.01);
  const RowMatrixXf queries = Embedded(2001, 64, random, 0.05);
  const std::vector<int> one = NearestRowsPruned(queries, points, 1);
  EXPECT_EQ(NearestRowsPruned(queries, points, 2), one);
  EXPECT_EQ(NearestRowsPruned(queries, points, 3), one);
  EXPECT_EQ(one, NearestRowsFloat(queries, points, 1));
}

TEST(PrunedNearestRowsTest, DegenerateInputsGiveTheBruteForceAnswer) {
  std::mt19937 random(9);
  const RowMatrixXf queries = test::RandomRows(5, 4, random);
  EXPECT_EQ(NearestRowsPruned(queries, RowMatrixXf(0, 4)), std::vector<int>(5, -1));
  EXPECT_EQ(NearestRowsPruned(RowMatrixXf(0, 4), test::RandomRows(100, 4, random)).size(),
            0u);
  EXPECT_EQ(NearestRowsPruned(queries, test::RandomRows(100, 5, random)),
            std::vector<int>(5, -1));
  const RowMatrixXf one = test::RandomRows(1, 4, random);
  EXPECT_EQ(NearestRowsPruned(queries, one), std::vector<int>(5, 0));
  EXPECT_EQ(NearestRowsPruned(RowMatrixXf(5, 0), RowMatrixXf(40, 0)),
            NearestRowsFloat(RowMatrixXf(5, 0), RowMatrixXf(40, 0)));
  // Non-finite or huge values: never an index out of range, the brute-force answer.
  for (const float bad_value : {std::numeric_limits<float>::quiet_NaN(),
                                std::numeric_limits<float>::infinity(), 1e20f}) {
    RowMatrixXf bad = test::RandomRows(60, 4, random);
    bad(3, 1) = bad_value;
    const RowMatrixXf many = test::RandomRows(50, 4, random);
    const std::pair<const RowMatrixXf*, const RowMatrixXf*> cases[] = {{&many, &bad},
                                                                       {&bad, &many}};
    for (const auto& [q, p] : cases) {
      const std::vector<int> found = NearestRowsPruned(*q, *p);
      EXPECT_EQ(found, NearestRowsFloat(*q, *p));
      for (const int t : found) {
        EXPECT_GE(t, 0);
        EXPECT_LT(t, p->rows());
      }
    }
  }
}

}  // namespace
}  // namespace cmaps::internal
