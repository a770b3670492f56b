// Candidate maps of a pair guided by matched extremities (issue 16: different bodies
// of one kind). The extremities of both shapes are matched (extremities.h); each of
// the best `alternatives` matches guides the matcher (pairwise_matcher.h: landmarks of
// its initial functional map and fixed points of ZoomOut), and the unguided matcher
// gives one more candidate. Which candidate is right is decided over the collection
// (candidate_selection.h), not here.
//
// Why: the extremities' geodesic distances survive a change of body where the fine
// eigenfunctions do not, so a right extremity match fixes which limb goes where, and
// the guided map is then far better than the unguided one (SHREC'07 ant: about 0.03
// against 0.2 on most pairs, docs/RESULTS.md). But the best match by agreement is the
// wrong one on about a fifth of the pairs (mostly a symmetry of the body: its
// extremities' distances are the same), and neither the map's distortion nor its
// orientation tells them apart; their cycles with the other shapes do.
#ifndef CMAPS_INITIAL_EXTREMITY_MATCHER_H_
#define CMAPS_INITIAL_EXTREMITY_MATCHER_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/extremities.h"
#include "cmaps/initial/pairwise_matcher.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct ExtremityMatcherOptions {
  ExtremityOptions extremities;
  int alternatives = 2;  // extremity matches tried per pair, best agreement first
  absl::Status Validate() const;
};

// The candidates of one pair: the unguided map (MatchShapes) first, then the maps
// guided by the extremity matches, best agreement first; only the unguided one when
// no extremity match has enough agreeing pairs. Fails as MatchShapes fails, or on bad
// options. `*_extremities` are FindExtremities of the shapes.
absl::StatusOr<std::vector<PairwiseMatch>> MatchCandidatesByExtremities(
    const Shape& source, const ShapeSpectrum& source_spectrum,
    const std::vector<int>& source_extremities, const Shape& target,
    const ShapeSpectrum& target_spectrum, const std::vector<int>& target_extremities,
    const MatcherOptions& matcher, const ExtremityMatcherOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_INITIAL_EXTREMITY_MATCHER_H_
