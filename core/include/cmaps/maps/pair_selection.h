// Which ordered shape pairs receive an initial map, for experiments on synthetic
// model graphs: all pairs (a complete M_init, valence G = n - 1), or a sparse, seeded,
// connected random graph of roughly fixed valence (the paper's M_init is sparse).
#ifndef CMAPS_MAPS_PAIR_SELECTION_H_
#define CMAPS_MAPS_PAIR_SELECTION_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

struct PairSelectionOptions {
  // 0: all n (n - 1) ordered pairs. K > 0: an undirected random graph, connected (it
  // starts from a random Hamiltonian cycle), then edges added at random until every
  // shape has at least K neighbours (K >= n - 1 gives all pairs); each edge {i, j}
  // yields both maps i -> j and j -> i, so G is about K (exactly K when K is even and
  // the pairing works out, otherwise a few shapes get K + 1).
  int degree = 0;
  uint64_t seed = 1;  // std::mt19937_64 seed; same seed, same pairs
  absl::Status Validate() const;
};

// Bounds the n x n work and memory of SelectPairs.
inline constexpr int kMaxPairSelectionShapes = 5000;

// Ordered pairs (source, target), sorted. Fails (InvalidArgument) on bad options or
// num_shapes outside [2, kMaxPairSelectionShapes].
absl::StatusOr<std::vector<std::pair<int, int>>> SelectPairs(
    int num_shapes, const PairSelectionOptions& options);

}  // namespace cmaps

#endif  // CMAPS_MAPS_PAIR_SELECTION_H_
