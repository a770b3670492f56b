// Snapping vertex correspondences to samples (rule documented in vertex_map.h).
#include "cmaps/maps/vertex_map.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "maps/internal/sample_votes.h"
#include "maps/internal/snap_distance.h"

namespace cmaps {

absl::StatusOr<InitialMap> SnapToSamples(const VertexMap& map, const Shape& source,
                                         const Shape& target, SnapSummary* summary) {
  const std::string name = absl::StrCat("vertex map ", source.name, " -> ", target.name);
  if (map.source == map.target) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": source equals target"));
  }
  if (map.source_vertices.size() != map.target_vertices.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": ", map.source_vertices.size(), " source vertices but ",
                     map.target_vertices.size(), " target vertices"));
  }
  if (!(map.weight > 0.0) || !std::isfinite(map.weight)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": weight must be positive and finite, got ", map.weight));
  }
  const int source_vertices = static_cast<int>(source.vertex_to_sample.size());
  const int target_vertices = static_cast<int>(target.vertex_to_sample.size());
  internal::SampleVotes votes(source.num_samples());
  SnapSummary local;
  for (size_t r = 0; r < map.source_vertices.size(); ++r) {
    const int v = map.source_vertices[r];
    const int u = map.target_vertices[r];
    if (v < 0 || v >= source_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": row ", r, ": source vertex ", v, " outside [0, ",
                       source_vertices, ")"));
    }
    if (u < 0 || u >= target_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": row ", r, ": target vertex ", u, " outside [0, ",
                       target_vertices, ")"));
    }
    ++local.rows;
    const int s = source.vertex_to_sample[v];
    const int t = target.vertex_to_sample[u];
    if (s < 0 || s >= source.num_samples() || t < 0 || t >= target.num_samples()) {
      ++local.skipped_rows;
      continue;
    }
    votes.Add(s, t, internal::DistanceToSample(source, v, s), static_cast<int64_t>(r));
  }
  InitialMap result;
  result.source = map.source;
  result.target = map.target;
  result.weight = map.weight;
  result.map = votes.Resolve(&local.outvoted_rows, &local.mapped_samples);
  if (summary != nullptr) {
    summary->rows += local.rows;
    summary->skipped_rows += local.skipped_rows;
    summary->outvoted_rows += local.outvoted_rows;
    summary->mapped_samples += local.mapped_samples;
  }
  return result;
}

}  // namespace cmaps
