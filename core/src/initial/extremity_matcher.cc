// Candidate maps guided by matched extremities (see extremity_matcher.h).
#include "cmaps/initial/extremity_matcher.h"

#include <utility>

#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status ExtremityMatcherOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(extremities.Validate());
  if (alternatives < 1 || alternatives > 8) {
    return absl::InvalidArgumentError("extremity alternatives must be in [1, 8]");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<PairwiseMatch>> MatchCandidatesByExtremities(
    const Shape& source, const ShapeSpectrum& source_spectrum,
    const std::vector<int>& source_extremities, const Shape& target,
    const ShapeSpectrum& target_spectrum, const std::vector<int>& target_extremities,
    const MatcherOptions& matcher, const ExtremityMatcherOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  std::vector<PairwiseMatch> out;
  CMAPS_ASSIGN_OR_RETURN(
      PairwiseMatch unguided,
      MatchShapes(source, source_spectrum, target, target_spectrum, matcher));
  out.push_back(std::move(unguided));
  for (const ExtremityMatch& guide :
       MatchExtremities(source, source_extremities, target, target_extremities,
                        options.extremities, options.alternatives)) {
    CMAPS_ASSIGN_OR_RETURN(PairwiseMatch match,
                           MatchShapes(source, source_spectrum, target, target_spectrum,
                                       matcher, guide.map));
    out.push_back(std::move(match));
  }
  return out;
}

}  // namespace cmaps
