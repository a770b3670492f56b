// The consistent choice among candidate maps on a hand-built collection with a known
// answer: shapes that are the same line of samples (d = |a - b| / 10), right maps the
// identity, wrong candidates the reversal s -> M - 1 - s. Every cycle of right maps
// closes exactly; a reversal on one pair opens every cycle through it.
#include "cmaps/initial/candidate_selection.h"

#include <gtest/gtest.h>

#include <numeric>
#include <set>
#include <utility>
#include <vector>

namespace cmaps {
namespace {

constexpr int kSamples = 20;

Shape Line() {
  Shape shape;
  shape.samples.resize(kSamples);
  std::iota(shape.samples.begin(), shape.samples.end(), 0);
  shape.distances.resize(kSamples, kSamples);
  for (int a = 0; a < kSamples; ++a) {
    for (int b = 0; b < kSamples; ++b) shape.distances(a, b) = std::abs(a - b) / 10.0f;
  }
  return shape;
}

PointMap Identity() {
  PointMap map(kSamples);
  std::iota(map.begin(), map.end(), 0);
  return map;
}

PointMap Reversal() {
  PointMap map(kSamples);
  for (int s = 0; s < kSamples; ++s) map[s] = kSamples - 1 - s;
  return map;
}

TEST(CandidateSelectionTest, CyclesOutVoteWrongFirstChoices) {
  const std::vector<Shape> shapes(5, Line());
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (i != j) pairs.emplace_back(i, j);
    }
  }
  // Wrong first choices on 4 of the 20 pairs, one of them with a third candidate.
  const std::set<int> wrong_first = {1, 6, 11, 17};
  std::vector<std::vector<PointMap>> candidates;
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    if (wrong_first.count(p) > 0) {
      candidates.push_back({Reversal(), Identity()});
    } else {
      candidates.push_back({Identity(), Reversal()});
    }
  }
  PointMap shifted = Identity();
  for (int& image : shifted) image = std::min(image + 3, kSamples - 1);
  candidates[6] = {Reversal(), shifted, Identity()};
  const CandidateSelection selection =
      SelectConsistentCandidates(shapes, pairs, candidates);
  ASSERT_EQ(selection.chosen.size(), pairs.size());
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    EXPECT_EQ(candidates[p][selection.chosen[p]], Identity()) << "pair " << p;
  }
  EXPECT_EQ(selection.changed, 4);
  EXPECT_GE(selection.sweeps, 2);  // the last sweep changes nothing
}

TEST(CandidateSelectionTest, APairWithoutCyclesKeepsItsFirstCandidate) {
  const std::vector<Shape> shapes(3, Line());
  // 0 -> 1 and 1 -> 2 close no cycle: nothing to compare against.
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}};
  const std::vector<std::vector<PointMap>> candidates = {{Reversal(), Identity()},
                                                         {Identity(), Reversal()}};
  const CandidateSelection selection =
      SelectConsistentCandidates(shapes, pairs, candidates);
  EXPECT_EQ(selection.chosen, (std::vector<int>{0, 0}));
  EXPECT_EQ(selection.changed, 0);
}

TEST(CandidateSelectionTest, UnmappedRowsAreSkipped) {
  // 0 <-> 1 both ways: the 2-cycle decides. The right candidate of 0 -> 1 has half
  // its rows unmapped and must still win against a complete reversal.
  const std::vector<Shape> shapes(2, Line());
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 0}};
  PointMap partial = Identity();
  for (int s = 0; s < kSamples; s += 2) partial[s] = kUnmapped;
  const std::vector<std::vector<PointMap>> candidates = {{Reversal(), partial},
                                                         {Identity()}};
  const CandidateSelection selection =
      SelectConsistentCandidates(shapes, pairs, candidates);
  EXPECT_EQ(selection.chosen, (std::vector<int>{1, 0}));
}

TEST(CandidateSelectionTest, MapDistanceIsTheMeanDistanceOfMappedRows) {
  const Shape line = Line();
  // |s - (19 - s)| / 10 averaged over s = 0..19 is 1.0; a row unmapped on one side
  // drops out (rows 0 and 19 differ by 1.9 each, the remaining 18 rows average 0.9).
  EXPECT_NEAR(MapDistance(line, Identity(), Reversal()), 1.0, 1e-6);
  PointMap partial = Identity();
  partial[0] = partial[19] = kUnmapped;
  EXPECT_NEAR(MapDistance(line, partial, Reversal()), 0.9, 1e-6);
  EXPECT_EQ(MapDistance(line, Identity(), Identity()), 0.0);
}

}  // namespace
}  // namespace cmaps
