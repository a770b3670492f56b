// The error of each cycle of maps that starts at one shape (the terms behind the
// cycle columns of Table 1 and eq 16, quality.h): for a 2-cycle (i, j) the distances
// d_i(s, phi_ji(phi_ij(s))), for a 3-cycle (i, j, k) d_i(s, phi_ki(phi_jk(phi_ij(s)))),
// over the samples s of S_i, in units of sigma. Lets a user find the shapes whose maps
// break consistency.
#ifndef CMAPS_NETWORK_CYCLE_ERRORS_H_
#define CMAPS_NETWORK_CYCLE_ERRORS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/network/network.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct CycleError {
  std::vector<int> shapes;  // the cycle: shapes[0] = the start, then the shapes visited
  double mean = 0.0;        // mean over the start's samples mapped all the way round;
                            // +infinity when none is (the worst, never a perfect 0)
  double max = 0.0;
  int64_t unmapped = 0;  // samples left out: unmapped somewhere along the cycle
};

// Every 2-cycle from `start` (n - 1 of them) and its 3-cycles: all (n-1)(n-2) when
// there are at most max_three_cycles, else that many distinct ones drawn uniformly
// with `seed`, sorted. InvalidArgument for a start out of range, max_three_cycles < 0,
// sigma <= 0, or shapes that do not fit the network.
absl::StatusOr<std::vector<CycleError>> CycleErrorsFrom(const Network& network,
                                                        std::span<const Shape> shapes,
                                                        double sigma, int start,
                                                        int max_three_cycles,
                                                        uint64_t seed = 20121106);

}  // namespace cmaps

#endif  // CMAPS_NETWORK_CYCLE_ERRORS_H_
