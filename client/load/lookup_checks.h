// Checks of point lookups against the reference, shared by the unary and the
// streaming lookup scenarios.
#ifndef CMAPS_CLIENT_LOAD_LOOKUP_CHECKS_H_
#define CMAPS_CLIENT_LOAD_LOOKUP_CHECKS_H_

#include <string>

#include "cmaps/v1/maps.pb.h"
#include "reference.h"
#include "scenario.h"

namespace cmaps::load {

// A request of `points` random vertices of a random pair i != j.
v1::LookupPointsRequest RandomLookup(const Target& target, int points, Rng& rng);

// "" when `response` is what the library answers for `request` at `version`, else
// what differs.
std::string CheckLookup(Reference& reference, uint64_t version,
                        const v1::LookupPointsRequest& request,
                        const v1::LookupPointsResponse& response);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_LOOKUP_CHECKS_H_
