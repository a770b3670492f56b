// One map per pair out of several candidates, chosen for consistency over the
// collection (issue 16): iterated conditional modes on the cycle distortion.
//
// For a pair (i, j) with current choices X, the cost of candidate c is the mean, over
// the short cycles through the pair that the pairs close, of the mean geodesic
// distance (units of sqrt(area)) between where the cycle takes a sample and where it
// should be:
//   2-cycles  i -> j -> i:      d_i(s, X_ji(c(s)))
//   3-cycles  i -> k -> j vs c: d_j(c(s), X_kj(X_ik(s)))
// (the paper's cycle-consistency measure, eq 16, on the candidates). Sweeps over the
// pairs replace each choice by its cheapest candidate until no choice changes or
// max_sweeps pass. A wrong candidate of a pair is inconsistent with the right maps of
// the other pairs, so as long as most first choices are right, their cycles out-vote
// it. Pairs without a cycle, or with a single candidate, keep their first one.
#ifndef CMAPS_INITIAL_CANDIDATE_SELECTION_H_
#define CMAPS_INITIAL_CANDIDATE_SELECTION_H_

#include <span>
#include <utility>
#include <vector>

#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct CandidateSelection {
  std::vector<int> chosen;  // per pair: index into its candidates
  int sweeps = 0;
  int changed = 0;  // pairs whose choice is not their first candidate
};

// pairs[p] = (source, target) shape indices, no pair twice; candidates[p]: the pair's
// candidate sample maps (at least one each, images in the target's samples or
// kUnmapped), first choice first.
CandidateSelection SelectConsistentCandidates(
    std::span<const Shape> shapes, std::span<const std::pair<int, int>> pairs,
    std::span<const std::vector<PointMap>> candidates, int max_sweeps = 10);

// Mean over the source samples of d_target(a(s), b(s)) (rows unmapped in either map
// skipped; 0 when none is left): how far apart two maps into `target` are.
double MapDistance(const Shape& target, const PointMap& a, const PointMap& b);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_CANDIDATE_SELECTION_H_
