#include "map_request.h"

#include <set>
#include <string>

#include "absl/strings/str_cat.h"

namespace cmaps::server {
namespace {

// The pair's shape indices, or NOT_FOUND naming the field.
absl::StatusOr<std::pair<int, int>> ResolvePair(const LoadedVersion& version,
                                                const v1::ShapePair& pair,
                                                const std::string& field) {
  absl::StatusOr<int> i = version.FindShape(pair.source(), field + ".source");
  if (!i.ok()) return i.status();
  absl::StatusOr<int> j = version.FindShape(pair.target(), field + ".target");
  if (!j.ok()) return j.status();
  return std::make_pair(*i, *j);
}

}  // namespace

absl::Status CheckMapLevel(v1::MapLevel level) {
  if (level == v1::MAP_LEVEL_SAMPLES || level == v1::MAP_LEVEL_VERTICES) {
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(
      "level: must be MAP_LEVEL_SAMPLES or MAP_LEVEL_VERTICES");
}

absl::StatusOr<std::pair<int, int>> MapRequestPair(const LoadedVersion& version,
                                                   const v1::GetMapRequest& request) {
  absl::StatusOr<int> i = version.FindShape(request.source(), "source");
  if (!i.ok()) return i.status();
  absl::StatusOr<int> j = version.FindShape(request.target(), "target");
  if (!j.ok()) return j.status();
  return std::make_pair(*i, *j);
}

absl::StatusOr<std::vector<std::pair<int, int>>> MapsRequestPairs(
    const LoadedVersion& version, const v1::GetMapsRequest& request) {
  const bool initial = request.initial();
  if (initial && request.level() != v1::MAP_LEVEL_SAMPLES) {
    return absl::InvalidArgumentError("level: initial maps are at MAP_LEVEL_SAMPLES");
  }
  const std::optional<ModelGraph>& graph = version.collection().initial;
  if (initial && !graph) {
    return absl::FailedPreconditionError(absl::StrCat("initial: the snapshot of version ",
                                                      version.version(),
                                                      " holds no initial maps"));
  }
  std::vector<std::pair<int, int>> pairs;
  if (request.pairs().empty() && initial) {
    for (const InitialMap& map : graph->maps())
      pairs.emplace_back(map.source, map.target);
  } else if (request.pairs().empty()) {
    const int n = version.num_shapes();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j) pairs.emplace_back(i, j);
      }
    }
  }
  std::set<std::pair<int, int>> seen;
  for (int k = 0; k < request.pairs_size(); ++k) {
    absl::StatusOr<std::pair<int, int>> ij =
        ResolvePair(version, request.pairs(k), absl::StrCat("pairs[", k, "]"));
    if (!ij.ok()) return ij.status();
    if (seen.insert(*ij).second) pairs.push_back(*ij);
  }
  return pairs;
}

}  // namespace cmaps::server
