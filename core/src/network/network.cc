// Network: validation of M_seed, the edges of G it induces, options and summary.
#include "cmaps/network/network.h"

#include <cmath>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

absl::Status CheckMap(const PointMap& map, const std::vector<float>& weights, int size,
                      int target_size, const char* what, int pair) {
  if (static_cast<int>(map.size()) != size || static_cast<int>(weights.size()) != size) {
    return absl::InvalidArgumentError(
        absl::StrCat("pair ", pair, ": ", what, " has ", map.size(), " entries and ",
                     weights.size(), " weights, want ", size));
  }
  for (int s = 0; s < size; ++s) {
    if (map[s] == kUnmapped) continue;
    if (map[s] < 0 || map[s] >= target_size) {
      return absl::InvalidArgumentError(
          absl::StrCat("pair ", pair, ": ", what, " maps ", s, " to ", map[s]));
    }
    if (!(weights[s] > 0.0f) || !std::isfinite(weights[s])) {
      return absl::InvalidArgumentError(absl::StrCat(
          "pair ", pair, ": ", what, " weight of ", s, " not finite and > 0"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status NetworkOptions::Validate() const {
  if (edge_neighbors < 1)
    return absl::InvalidArgumentError("edge_neighbors must be >= 1");
  if (quality_neighbors < 1) {
    return absl::InvalidArgumentError("quality_neighbors must be >= 1");
  }
  if (!(max_cycle_quality >= 0.0)) {
    return absl::InvalidArgumentError("max_cycle_quality must be >= 0");
  }
  if (!(alignment_radius_sigmas >= 0.0) || !std::isfinite(alignment_radius_sigmas)) {
    return absl::InvalidArgumentError("alignment_radius_sigmas must be finite and >= 0");
  }
  if (!(hop_cost > 0.0) || !std::isfinite(hop_cost)) {
    return absl::InvalidArgumentError("hop_cost must be finite and > 0");
  }
  if (max_sampled_cycles < 1) {
    return absl::InvalidArgumentError("max_sampled_cycles must be >= 1");
  }
  if (greedy_target_budget < 0) {
    return absl::InvalidArgumentError("greedy_target_budget must be >= 0");
  }
  if (max_candidates < -1)
    return absl::InvalidArgumentError("max_candidates must be >= -1");
  return absl::OkStatus();
}

std::string NetworkSummary::BriefReport() const {
  return absl::StrFormat(
      "network: %d shapes, %d bases, %d map pairs; M_seed = %d tree + %d of %d "
      "candidates "
      "(refused: %d cycle, %d neighbour); qual_cycle %.3f -> %.3f, nb %.4f -> %.4f "
      "(cycles: %d+%d%s); %.2f s, %.2f s CPU (weights %.2f with %d pairs reused, greedy "
      "%.2f, index %.2f); "
      "%.1f MB network, %.1f MB greedy",
      num_shapes, num_bases, num_pairs, tree_pairs, candidates_accepted,
      candidates_considered, rejected_by_cycle, rejected_by_neighbor, cycle_before,
      cycle_after, neighbor_before, neighbor_after, sampled_two_cycles,
      sampled_three_cycles, cycles_sampled ? " sampled" : " all", total_seconds,
      cpu_seconds, weights_seconds, pairs_reused, greedy_seconds, index_seconds,
      network_bytes / 1e6, greedy_bytes / 1e6);
}

absl::StatusOr<Network> Network::Create(std::vector<int> sample_counts,
                                        std::vector<int> base_shapes,
                                        std::vector<SeedPair> seed) {
  CMAPS_ASSIGN_OR_RETURN(
      VertexLayout layout,
      VertexLayout::Create(std::move(sample_counts), std::move(base_shapes)));
  const int n = layout.num_shapes();
  absl::flat_hash_set<int64_t> seen;
  std::vector<GraphEdge> edges;
  for (size_t p = 0; p < seed.size(); ++p) {
    const SeedPair& pair = seed[p];
    const int pi = static_cast<int>(p);
    if (pair.base < 0 || pair.base >= n || pair.shape < 0 || pair.shape >= n ||
        pair.base == pair.shape) {
      return absl::InvalidArgumentError(absl::StrCat("pair ", p, ": shapes (", pair.base,
                                                     ", ", pair.shape, ") invalid"));
    }
    if (!layout.is_base(pair.base)) {
      return absl::InvalidArgumentError(
          absl::StrCat("pair ", p, ": shape ", pair.base, " is not a base shape"));
    }
    if (!seen.insert(static_cast<int64_t>(pair.base) * n + pair.shape).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("pair (", pair.base, ", ", pair.shape, ") appears twice"));
    }
    if (std::isnan(pair.align_weight) || pair.align_weight < 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("pair ", p, ": bad align weight"));
    }
    const int mb = layout.num_samples(pair.base);
    const int mj = layout.num_samples(pair.shape);
    CMAPS_RETURN_IF_ERROR(CheckMap(pair.x, pair.x_weights, mb, mj, "X", pi));
    CMAPS_RETURN_IF_ERROR(CheckMap(pair.y, pair.y_weights, mj, mb, "Y", pi));
    for (int u = 0; u < mb; ++u) {
      if (pair.x[u] != kUnmapped) {
        edges.push_back({layout.vertex(pair.base, u),
                         layout.vertex(pair.shape, pair.x[u]), pair.x_weights[u]});
      }
    }
    for (int s = 0; s < mj; ++s) {
      if (pair.y[s] != kUnmapped) {
        edges.push_back({layout.vertex(pair.shape, s),
                         layout.vertex(pair.base, pair.y[s]), pair.y_weights[s]});
      }
    }
  }
  Network network;
  CMAPS_ASSIGN_OR_RETURN(network.index_, QueryIndex::Build(std::move(layout), edges));
  network.seed_ = std::move(seed);
  return network;
}

size_t Network::MemoryBytes() const {
  size_t bytes = index_.MemoryBytes() + seed_.capacity() * sizeof(SeedPair);
  for (const SeedPair& p : seed_) {
    bytes += p.x.capacity() * sizeof(int) + p.y.capacity() * sizeof(int) +
             p.x_weights.capacity() * sizeof(float) +
             p.y_weights.capacity() * sizeof(float);
  }
  return bytes;
}

}  // namespace cmaps
