#include "cmaps/base/random_subset.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <utility>

namespace cmaps {

std::vector<int> RandomSubset(int n, int k, uint64_t seed) {
  std::vector<int> values(std::max(n, 0));
  std::iota(values.begin(), values.end(), 0);
  if (k >= n) return values;
  // The first k steps of a Fisher-Yates shuffle.
  std::mt19937_64 rng(seed);
  for (int i = 0; i < k; ++i) {
    const int pick = i + static_cast<int>(rng() % static_cast<uint64_t>(n - i));
    std::swap(values[i], values[pick]);
  }
  values.resize(std::max(k, 0));
  std::sort(values.begin(), values.end());
  return values;
}

}  // namespace cmaps
