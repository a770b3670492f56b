// How well each correspondence of a partial initial map agrees with the map's other
// correspondences on distances: the spectral matching of Leordeanu and Hebert (2005,
// docs/REFERENCES.md) restricted to the correspondences the map gives. A correct
// correspondence (s -> t) preserves distances to the other correct ones,
// d_S(s, s') ~ d_T(t, t'); a random one agrees with few. With the mapped rows
// r = 1..R of the map (s_r -> t_r), the affinity is eq 6's kernel
//   A(r, r') = exp(-(d_S(s_r, s_r') - d_T(t_r, t_r'))^2 / (2 sigma^2)),  A(r, r) = 0,
// and the weights are A's leading eigenvector (power iteration from the uniform
// vector), scaled so that the largest is 1. A whole map mirrored left-right keeps its
// distances and so its weights: outvoting flips is the synchronisation's job
// (permutation_synchronization.h). O(R^2) per iteration.
#ifndef CMAPS_SYNC_CORRESPONDENCE_CONSISTENCY_H_
#define CMAPS_SYNC_CORRESPONDENCE_CONSISTENCY_H_

#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

// weights[s] in [0, 1] for every mapped source sample s of `map` (0 where unmapped),
// `source` and `target` the map's shapes, sigma > 0 in the units of Shape::distances.
// A map with fewer than 3 mapped rows gets weight 1 on each (nothing to compare).
// Fails (InvalidArgument) when the map does not fit the shapes, sigma is not positive
// or iterations < 1.
absl::StatusOr<std::vector<double>> CorrespondenceConsistency(const InitialMap& map,
                                                              const Shape& source,
                                                              const Shape& target,
                                                              double sigma,
                                                              int iterations = 20);

}  // namespace cmaps

#endif  // CMAPS_SYNC_CORRESPONDENCE_CONSISTENCY_H_
