// A seeded uniform subset of {0, ..., n - 1}, the same on every platform (the draws are
// our own: std::shuffle's and the distributions' are not specified by the standard).
#ifndef CMAPS_BASE_RANDOM_SUBSET_H_
#define CMAPS_BASE_RANDOM_SUBSET_H_

#include <cstdint>
#include <vector>

namespace cmaps {

// min(n, k) distinct values of [0, n), each subset of that size equally likely up to
// the modulo bias of 64-bit draws; sorted. Every value when k >= n.
std::vector<int> RandomSubset(int n, int k, uint64_t seed);

}  // namespace cmaps

#endif  // CMAPS_BASE_RANDOM_SUBSET_H_
