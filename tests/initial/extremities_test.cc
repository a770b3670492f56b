// Extremities and their matching on star-shaped metric spaces, where the answer is
// known by hand: a centre with straight arms, sampled every 0.05, distances along the
// tree (d = |t - u| on one arm, t + u across arms). The tips are the only local
// maxima of the average geodesic distance, longer arms' tips have larger ones, and the
// matching must pair tips of corresponding arms.
#include "cmaps/initial/extremities.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

namespace cmaps {
namespace {

struct Star {
  Shape shape;
  std::vector<int> tips;  // sample of each arm's tip, in arm order
};

// Arms of the given lengths; the samples are shuffled with `seed`, so sample ids say
// nothing about arms.
Star MakeStar(const std::vector<double>& arms, uint64_t seed) {
  struct Point {
    int arm;  // -1: the centre
    double t;
  };
  std::vector<Point> points = {{-1, 0.0}};
  std::vector<int> tip_point;
  for (int a = 0; a < static_cast<int>(arms.size()); ++a) {
    const int steps = static_cast<int>(std::lround(arms[a] / 0.05));
    for (int k = 1; k <= steps; ++k) points.push_back({a, arms[a] * k / steps});
    tip_point.push_back(static_cast<int>(points.size()) - 1);
  }
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> sample_of(points.size());
  for (size_t s = 0; s < order.size(); ++s) sample_of[order[s]] = static_cast<int>(s);
  Star out;
  const int m = static_cast<int>(points.size());
  out.shape.samples.resize(m);
  std::iota(out.shape.samples.begin(), out.shape.samples.end(), 0);
  out.shape.distances.resize(m, m);
  for (int x = 0; x < m; ++x) {
    for (int y = 0; y < m; ++y) {
      const Point& p = points[order[x]];
      const Point& q = points[order[y]];
      out.shape.distances(x, y) =
          static_cast<float>(p.arm == q.arm ? std::abs(p.t - q.t) : p.t + q.t);
    }
  }
  for (const int t : tip_point) out.tips.push_back(sample_of[t]);
  return out;
}

TEST(ExtremitiesTest, TheTipsAreTheExtremitiesLongestFirst) {
  const Star star = MakeStar({1.0, 1.4, 1.8, 2.2}, 1);
  const std::vector<int> found = FindExtremities(star.shape);
  EXPECT_EQ(found,
            (std::vector<int>{star.tips[3], star.tips[2], star.tips[1], star.tips[0]}));
}

TEST(ExtremitiesTest, MaxExtremitiesKeepsTheLargestAverageDistances) {
  const Star star = MakeStar({1.0, 1.4, 1.8, 2.2}, 2);
  ExtremityOptions options;
  options.max_extremities = 2;
  EXPECT_EQ(FindExtremities(star.shape, options),
            (std::vector<int>{star.tips[3], star.tips[2]}));
}

TEST(ExtremitiesTest, MatchesTheTipsOfCorrespondingArms) {
  // The target is another body of the same kind: every arm 20% longer, one arm 10%
  // longer again, samples in another order.
  const Star source = MakeStar({1.0, 1.5, 2.0, 2.6}, 3);
  const Star target = MakeStar({1.2, 1.8, 2.64, 3.12}, 4);
  const std::vector<ExtremityMatch> matches =
      MatchExtremities(source.shape, FindExtremities(source.shape), target.shape,
                       FindExtremities(target.shape));
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].num_matches, 4);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(matches[0].map[source.tips[a]], target.tips[a]);
  int mapped = 0;
  for (const int image : matches[0].map) mapped += image != kUnmapped;
  EXPECT_EQ(mapped, 4);
  EXPECT_GT(matches[0].agreement, 0.0);
}

TEST(ExtremitiesTest, ASymmetricBodyGivesBothAnswers) {
  // Two equal arms and a short one: the identity and the swap of the equal arms are
  // both exact, share only the short arm's pair, and must be the two alternatives.
  const Star source = MakeStar({1.0, 2.0, 2.0}, 5);
  const Star target = MakeStar({1.0, 2.0, 2.0}, 6);
  const std::vector<ExtremityMatch> matches =
      MatchExtremities(source.shape, FindExtremities(source.shape), target.shape,
                       FindExtremities(target.shape), {}, 3);
  ASSERT_EQ(matches.size(), 2u);
  std::set<std::vector<int>> answers;
  for (const ExtremityMatch& match : matches) {
    ASSERT_EQ(match.num_matches, 3);
    EXPECT_NEAR(match.agreement, 3.0, 1e-9);  // W = 1 for each of the 3 pairs of pairs
    answers.insert({match.map[source.tips[0]], match.map[source.tips[1]],
                    match.map[source.tips[2]]});
  }
  EXPECT_EQ(answers, (std::set<std::vector<int>>{
                         {target.tips[0], target.tips[1], target.tips[2]},
                         {target.tips[0], target.tips[2], target.tips[1]}}));
}

TEST(ExtremitiesTest, TooFewExtremitiesGiveNoMatch) {
  const Star source = MakeStar({1.0, 2.0}, 7);
  const Star target = MakeStar({1.0, 2.0}, 8);
  EXPECT_EQ(FindExtremities(source.shape).size(), 2u);
  EXPECT_TRUE(MatchExtremities(source.shape, FindExtremities(source.shape), target.shape,
                               FindExtremities(target.shape))
                  .empty());
  EXPECT_TRUE(FindExtremities(Shape()).empty());
}

TEST(ExtremitiesTest, OptionsValidate) {
  EXPECT_TRUE(ExtremityOptions().Validate().ok());
  ExtremityOptions bad;
  bad.radius = 0.0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.max_extremities = 1;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.tolerance = -1.0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.min_agreement = 1.5;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.min_landmarks = 1;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace cmaps
