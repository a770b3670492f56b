// The checks of GetMap and GetMaps requests against the version they name: the level,
// the shapes of each pair, and (GetMaps) which pairs an empty list means. Free of the
// reactors, so the request fuzzer (fuzz/server_requests_fuzzer.cc) reaches them.
#ifndef CMAPS_SERVER_MAP_REQUEST_H_
#define CMAPS_SERVER_MAP_REQUEST_H_

#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/v1/maps.pb.h"
#include "loaded_version.h"

namespace cmaps::server {

// INVALID_ARGUMENT unless `level` is MAP_LEVEL_SAMPLES or MAP_LEVEL_VERTICES.
absl::Status CheckMapLevel(v1::MapLevel level);

// GetMap's pair (i, j), or NOT_FOUND naming "source" or "target".
absl::StatusOr<std::pair<int, int>> MapRequestPair(const LoadedVersion& version,
                                                   const v1::GetMapRequest& request);

// GetMaps' pairs, distinct, in the order listed: every ordered pair (or, with
// `initial`, every initial map) when none is listed. INVALID_ARGUMENT for initial maps
// at the vertex level, FAILED_PRECONDITION when the version holds no initial maps,
// NOT_FOUND naming "pairs[k].source" or "pairs[k].target".
absl::StatusOr<std::vector<std::pair<int, int>>> MapsRequestPairs(
    const LoadedVersion& version, const v1::GetMapsRequest& request);

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_MAP_REQUEST_H_
