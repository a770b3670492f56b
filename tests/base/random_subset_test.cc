// RandomSubset: size, order, distinctness, the whole range when k >= n, the same draws
// for the same seed, and every value drawn about equally often over many seeds.
#include "cmaps/base/random_subset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace cmaps {
namespace {

TEST(RandomSubsetTest, SortedDistinctValuesOfTheRange) {
  EXPECT_EQ(RandomSubset(4, 4, 1), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(RandomSubset(4, 9, 1), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(RandomSubset(4, 0, 1).empty());
  EXPECT_TRUE(RandomSubset(0, 3, 1).empty());
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const std::vector<int> s = RandomSubset(30, 7, seed);
    ASSERT_EQ(s.size(), 7u);
    EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
    EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end());
    EXPECT_GE(s.front(), 0);
    EXPECT_LT(s.back(), 30);
  }
  EXPECT_EQ(RandomSubset(50, 10, 7), RandomSubset(50, 10, 7));
  EXPECT_NE(RandomSubset(50, 10, 7), RandomSubset(50, 10, 8));
}

TEST(RandomSubsetTest, EveryValueAboutEquallyOften) {
  // 2000 draws of 10 of 50: each value 400 times on average, standard deviation
  // sqrt(2000 * 0.2 * 0.8) = 18; the bounds are 5.5 deviations away.
  std::vector<int> hits(50, 0);
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    for (int v : RandomSubset(50, 10, seed)) ++hits[v];
  }
  for (int v = 0; v < 50; ++v) {
    EXPECT_GT(hits[v], 300) << v;
    EXPECT_LT(hits[v], 500) << v;
  }
}

}  // namespace
}  // namespace cmaps
