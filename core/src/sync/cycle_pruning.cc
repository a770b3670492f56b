#include "cmaps/sync/cycle_pruning.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/maps/map_cycle_scores.h"

namespace cmaps {
namespace {

// Whether `to` is reachable from `from` along the maps with keep[m] (directed).
bool Reachable(const ModelGraph& graph, const std::vector<bool>& keep, int from, int to) {
  std::vector<bool> seen(graph.num_shapes(), false);
  std::vector<int> stack = {from};
  seen[from] = true;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (i == to) return true;
    for (const int m : graph.out_maps(i)) {
      const int j = graph.maps()[m].target;
      if (keep[m] && !seen[j]) {
        seen[j] = true;
        stack.push_back(j);
      }
    }
  }
  return false;
}

}  // namespace

absl::Status CyclePruningOptions::Validate() const {
  if (!(min_score_sigma >= 0.0 && std::isfinite(min_score_sigma)) ||
      !(relative_score >= 1.0 && std::isfinite(relative_score))) {
    return absl::InvalidArgumentError(
        "cycle pruning needs min_score_sigma >= 0 and relative_score >= 1");
  }
  return absl::OkStatus();
}

std::string CyclePruningSummary::BriefReport() const {
  return absl::StrFormat(
      "cycle pruning: %d of %d maps left out (%d above the bounds), median score %.2f "
      "sigma",
      left_out, maps, candidates, median_score);
}

absl::StatusOr<ModelGraph> PruneInconsistentMaps(const ModelGraph& graph,
                                                 std::span<const Shape> shapes,
                                                 double sigma,
                                                 const CyclePruningOptions& options,
                                                 CyclePruningSummary* summary) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CyclePruningSummary local;
  local.maps = static_cast<int>(graph.maps().size());
  const int64_t n = graph.num_shapes();
  const bool complete = static_cast<int64_t>(graph.maps().size()) == n * (n - 1);
  if (!options.enabled || (options.sparse_graphs_only && complete) ||
      graph.maps().empty() || !(sigma > 0.0)) {
    if (summary != nullptr) *summary = local;
    return graph;
  }
  const std::vector<MapCycleScore> scores = MapCycleScores(graph, shapes);
  std::vector<double> values;
  for (const MapCycleScore& s : scores) values.push_back(s.score / sigma);
  std::vector<double> sorted = values;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  local.median_score = sorted[sorted.size() / 2];
  const double bound =
      std::max(options.min_score_sigma, options.relative_score * local.median_score);
  std::vector<int> candidates;
  for (size_t m = 0; m < values.size(); ++m) {
    if (values[m] > bound) candidates.push_back(static_cast<int>(m));
  }
  std::sort(candidates.begin(), candidates.end(),
            [&](int a, int b) { return values[a] > values[b]; });
  local.candidates = static_cast<int>(candidates.size());
  std::vector<bool> keep(graph.maps().size(), true);
  // Leaving i -> j out keeps every shape's reach (the diffusion walks from each base
  // along directed maps) exactly when j stays reachable from i: any path through
  // i -> j can take the detour.
  for (const int m : candidates) {
    keep[m] = false;
    if (Reachable(graph, keep, graph.maps()[m].source, graph.maps()[m].target)) {
      ++local.left_out;
    } else {
      keep[m] = true;
    }
  }
  ModelGraph out(graph.num_shapes());
  const std::vector<int> samples = SampleCounts(shapes);
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    if (keep[m]) CMAPS_RETURN_IF_ERROR(out.AddMap(graph.maps()[m], samples));
  }
  if (summary != nullptr) *summary = local;
  return out;
}

}  // namespace cmaps
