// The nearest-neighbour kernel against a plain double-precision search: every answer
// is a true nearest row (up to float rounding of near ties), whatever the sizes (query
// and point counts that are not multiples of the kernel's 4 x 16 blocks), threads, or
// degenerate inputs.
#include "initial/internal/nearest_rows.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "testing/nearest_rows_reference.h"

namespace cmaps::internal {
namespace {

using test::BruteForceNearest;
using test::RowDistance;

TEST(NearestRowsTest, MatchesABruteForceSearchInDouble) {
  std::mt19937 random(3);
  for (const auto& [m, n, k] : {std::tuple{1, 1, 1},
                                {3, 5, 2},
                                {17, 33, 7},
                                {64, 16, 20},
                                {130, 257, 100},
                                {201, 999, 45}}) {
    const RowMatrixXf queries = test::RandomRows(m, k, random);
    const RowMatrixXf points = test::RandomRows(n, k, random);
    const std::vector<int> found = NearestRowsFloat(queries, points);
    ASSERT_EQ(static_cast<int>(found.size()), m);
    int exact = 0;
    for (int q = 0; q < m; ++q) {
      ASSERT_GE(found[q], 0);
      ASSERT_LT(found[q], n);
      const int best = BruteForceNearest(queries, q, points);
      exact += found[q] == best;
      // A different answer is a near tie: float rounding of |y|^2 - 2 <q, y>.
      EXPECT_LE(RowDistance(queries, q, points, found[q]),
                RowDistance(queries, q, points, best) +
                    1e-4 * (1.0 + queries.row(q).squaredNorm()))
          << m << " x " << n << " x " << k << ", query " << q;
    }
    EXPECT_GE(exact, m - 1 - m / 100) << m << " x " << n << " x " << k;
  }
}

TEST(NearestRowsTest, EqualRowsGiveTheFirstIndexAndThreadsDoNotChangeTheAnswer) {
  std::mt19937 random(5);
  RowMatrixXf points = test::RandomRows(300, 30, random);
  points.row(250) = points.row(40);  // duplicates: the first one wins
  points.row(41) = points.row(40);
  RowMatrixXf queries = test::RandomRows(517, 30, random);
  queries.row(7) = points.row(40);
  const std::vector<int> one = NearestRowsFloat(queries, points, 1);
  EXPECT_EQ(one[7], 40);
  EXPECT_EQ(NearestRowsFloat(queries, points, 2), one);
  EXPECT_EQ(NearestRowsFloat(queries, points, 3), one);
}

TEST(NearestRowsTest, DegenerateInputsGiveIndicesInRangeOrMinusOne) {
  std::mt19937 random(9);
  const RowMatrixXf queries = test::RandomRows(5, 4, random);
  EXPECT_EQ(NearestRowsFloat(queries, RowMatrixXf(0, 4)), std::vector<int>(5, -1));
  EXPECT_EQ(NearestRowsFloat(RowMatrixXf(0, 4), test::RandomRows(3, 4, random)).size(),
            0u);
  EXPECT_EQ(NearestRowsFloat(queries, test::RandomRows(3, 5, random)),
            std::vector<int>(5, -1));
  // Non-finite values never give an index out of range.
  RowMatrixXf bad = test::RandomRows(20, 4, random);
  bad(3, 1) = std::numeric_limits<float>::quiet_NaN();
  bad(4, 2) = std::numeric_limits<float>::infinity();
  for (const int t : NearestRowsFloat(queries, bad)) {
    EXPECT_GE(t, 0);
    EXPECT_LT(t, 20);
  }
  for (const int t : NearestRowsFloat(bad, queries)) {
    EXPECT_GE(t, 0);
    EXPECT_LT(t, 5);
  }
}

}  // namespace
}  // namespace cmaps::internal
