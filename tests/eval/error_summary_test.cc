// Tests of error summaries against hand-computed figures and a brute-force curve.
#include "cmaps/eval/error_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ErrorSummaryTest, HandMadeList) {
  const std::vector<double> errors = {0.0, 0.01, 0.05, 0.07, 0.1, 0.2, 0.3, kInf};
  const ErrorSummary s = SummarizeErrors(errors);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(s.num_infinite, 1);
  EXPECT_NEAR(s.mean, 0.73 / 7, 1e-15);
  EXPECT_DOUBLE_EQ(s.max_finite, 0.3);
  EXPECT_DOUBLE_EQ(s.fraction_under_005, 3.0 / 8);  // 0, 0.01, 0.05
  EXPECT_DOUBLE_EQ(s.fraction_under_010, 5.0 / 8);  // ... 0.07, 0.1
  EXPECT_DOUBLE_EQ(s.fraction_under_025, 6.0 / 8);  // ... 0.2
  ASSERT_EQ(s.thresholds.size(), 101u);
  ASSERT_EQ(s.cumulative.size(), 101u);
  EXPECT_DOUBLE_EQ(s.thresholds[0], 0.0);
  EXPECT_DOUBLE_EQ(s.thresholds[100], 0.25);
  EXPECT_DOUBLE_EQ(s.cumulative[0], 1.0 / 8);   // only the exact 0
  EXPECT_DOUBLE_EQ(s.cumulative[3], 1.0 / 8);   // 0.0075 < 0.01
  EXPECT_DOUBLE_EQ(s.cumulative[4], 2.0 / 8);   // 0.01
  EXPECT_DOUBLE_EQ(s.cumulative[19], 2.0 / 8);  // 0.0475
  EXPECT_DOUBLE_EQ(s.cumulative[20], 3.0 / 8);  // 0.05 (inclusive)
  EXPECT_DOUBLE_EQ(s.cumulative[79], 5.0 / 8);  // 0.1975
  EXPECT_DOUBLE_EQ(s.cumulative[80], 6.0 / 8);  // 0.2
  EXPECT_THAT(s.BriefReport(), HasSubstr("8 pairs"));
  EXPECT_THAT(s.BriefReport(), HasSubstr("37.5%"));
  EXPECT_THAT(s.BriefReport(), HasSubstr("1 unmapped"));
}

TEST(ErrorSummaryTest, CurveMatchesBruteForceCounts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 0.3);
  std::vector<double> errors(2000);
  for (double& e : errors) e = uniform(rng);
  // Some values exactly on thresholds.
  for (int i = 0; i <= 100; i += 7) errors.push_back(0.25 * i / 100);
  const ErrorSummary s = SummarizeErrors(errors);
  for (int i = 0; i <= 100; ++i) {
    const double threshold = 0.25 * i / 100;
    const auto below = std::count_if(errors.begin(), errors.end(),
                                     [&](double e) { return e <= threshold; });
    EXPECT_DOUBLE_EQ(s.cumulative[i], static_cast<double>(below) / errors.size()) << i;
    if (i > 0) {
      EXPECT_GE(s.cumulative[i], s.cumulative[i - 1]);
    }
  }
}

TEST(ErrorSummaryTest, MergeEqualsSummaryOfTheUnion) {
  const std::vector<double> a = {0.01, 0.02, 0.4, kInf};
  const std::vector<double> b = {0.05, 0.11, 0.0};
  ErrorAccumulator first, second;
  first.Add(a);
  second.Add(b);
  first.Merge(second);
  std::vector<double> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const ErrorSummary merged = first.Summary();
  const ErrorSummary direct = SummarizeErrors(all);
  EXPECT_EQ(merged.count, 7);
  EXPECT_EQ(merged.num_infinite, 1);
  EXPECT_DOUBLE_EQ(merged.mean, direct.mean);
  EXPECT_NEAR(merged.mean, (0.01 + 0.02 + 0.4 + 0.05 + 0.11) / 6, 1e-15);
  EXPECT_EQ(merged.cumulative, direct.cumulative);
  EXPECT_DOUBLE_EQ(merged.fraction_under_005, 4.0 / 7);
  EXPECT_DOUBLE_EQ(merged.max_finite, 0.4);
}

TEST(ErrorSummaryTest, NanIsAFailureAndNegativeIsZero) {
  const std::vector<double> errors = {std::nan(""), -0.5};
  const ErrorSummary s = SummarizeErrors(errors);
  EXPECT_EQ(s.count, 2);
  EXPECT_EQ(s.num_infinite, 1);
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.cumulative[0], 0.5);
  EXPECT_DOUBLE_EQ(s.fraction_under_025, 0.5);
}

TEST(ErrorSummaryTest, EmptyListGivesZeros) {
  const ErrorSummary s = SummarizeErrors({});
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.mean, 0.0);
  EXPECT_EQ(s.fraction_under_025, 0.0);
  EXPECT_EQ(s.cumulative.size(), 101u);
  EXPECT_THAT(s.BriefReport(), HasSubstr("0 pairs"));
}

}  // namespace
}  // namespace cmaps
