// Tests of the seeded pair selection for synthetic model graphs.
#include "cmaps/maps/pair_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace cmaps {
namespace {

// Connectivity by union-find over the undirected edges, independent of the code under
// test.
bool Connected(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& [a, b] : pairs) parent[find(a)] = find(b);
  for (int i = 0; i < n; ++i) {
    if (find(i) != find(0)) return false;
  }
  return true;
}

TEST(PairSelectionTest, DefaultOptionsValidate) {
  EXPECT_TRUE(PairSelectionOptions().Validate().ok());
  PairSelectionOptions bad;
  bad.degree = -1;
  EXPECT_FALSE(bad.Validate().ok());
  EXPECT_FALSE(SelectPairs(1, {}).ok());
  EXPECT_FALSE(SelectPairs(kMaxPairSelectionShapes + 1, {}).ok());
}

TEST(PairSelectionTest, AllOrderedPairs) {
  const absl::StatusOr<std::vector<std::pair<int, int>>> pairs = SelectPairs(5, {});
  ASSERT_TRUE(pairs.ok());
  ASSERT_EQ(pairs->size(), 20u);
  const std::set<std::pair<int, int>> unique(pairs->begin(), pairs->end());
  EXPECT_EQ(unique.size(), 20u);
  for (const auto& [a, b] : *pairs) EXPECT_NE(a, b);
  EXPECT_TRUE(std::is_sorted(pairs->begin(), pairs->end()));
  PairSelectionOptions big;
  big.degree = 4;  // >= n - 1: all pairs as well
  EXPECT_EQ(SelectPairs(5, big)->size(), 20u);
}

TEST(PairSelectionTest, SparseGraphIsConnectedSymmetricAndNearlyRegular) {
  for (const int n : {2, 3, 7, 30, 101}) {
    for (const int k : {1, 2, 3, 4, 6}) {
      if (k >= n - 1) continue;
      for (uint64_t seed = 1; seed <= 3; ++seed) {
        PairSelectionOptions options;
        options.degree = k;
        options.seed = seed;
        const absl::StatusOr<std::vector<std::pair<int, int>>> pairs =
            SelectPairs(n, options);
        ASSERT_TRUE(pairs.ok());
        const std::set<std::pair<int, int>> set(pairs->begin(), pairs->end());
        ASSERT_EQ(set.size(), pairs->size()) << "duplicates";
        std::vector<int> degree(n, 0);
        for (const auto& [a, b] : *pairs) {
          ASSERT_NE(a, b);
          ASSERT_TRUE(a >= 0 && a < n && b >= 0 && b < n);
          EXPECT_TRUE(set.count({b, a})) << "maps come in both directions";
          ++degree[a];
        }
        EXPECT_TRUE(Connected(n, *pairs)) << n << " " << k;
        const int lower = std::max(k, n > 2 ? 2 : 1);  // the cycle gives 2 already
        for (int i = 0; i < n; ++i) {
          EXPECT_GE(degree[i], lower);
          EXPECT_LE(degree[i], lower + 2) << "n " << n << " k " << k;
        }
        const double valence = static_cast<double>(pairs->size()) / n;
        EXPECT_LE(valence, lower + 1.0);
      }
    }
  }
}

TEST(PairSelectionTest, DeterministicGivenTheSeed) {
  PairSelectionOptions options;
  options.degree = 3;
  options.seed = 42;
  const auto a = SelectPairs(40, options);
  const auto b = SelectPairs(40, options);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  options.seed = 43;
  const auto c = SelectPairs(40, options);
  EXPECT_NE(*a, *c);
}

}  // namespace
}  // namespace cmaps
