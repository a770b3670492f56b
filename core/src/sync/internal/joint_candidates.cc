// Candidate selection for the joint optimisation (eq 8) and its fallbacks.
#include "sync/internal/joint_candidates.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace cmaps::sync_internal {

JointCandidates SelectJointCandidates(const SoftMap& soft,
                                      const Eigen::MatrixXf& row_distances, double delta,
                                      int fallback, int max_candidates,
                                      JointCandidateCounts* counts) {
  const int rows = static_cast<int>(soft.rows());
  // Own candidates of every row first; rows without any are filled from a neighbour.
  std::vector<std::vector<std::pair<int, double>>> own(rows);
  std::vector<std::pair<int, double>> entries;
  JointCandidateCounts local;
  for (int r = 0; r < rows; ++r) {
    entries.clear();
    for (SoftMap::InnerIterator it(soft, r); it; ++it) {
      if (it.value() > 0.0) entries.emplace_back(static_cast<int>(it.col()), it.value());
    }
    if (entries.empty()) continue;
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    int above = 0;
    while (above < static_cast<int>(entries.size()) && entries[above].second > delta) {
      ++above;
    }
    int keep = above;
    if (above == 0) {
      keep = std::min<int>(fallback, static_cast<int>(entries.size()));
      ++local.soft_fallback;
    } else if (above > max_candidates) {
      keep = max_candidates;
      ++local.capped;
    }
    own[r].assign(entries.begin(), entries.begin() + keep);
  }

  JointCandidates result;
  result.offsets.assign(1, 0);
  result.offsets.reserve(rows + 1);
  bool any = false;
  for (int r = 0; r < rows && !any; ++r) any = !own[r].empty();
  for (int r = 0; r < rows; ++r) {
    const std::vector<std::pair<int, double>>* chosen = &own[r];
    if (chosen->empty() && any) {
      // Nearest row with candidates of its own (ties: smaller id). O(rows) per empty
      // row, O(rows^2) at worst per map: cheap next to the optimisation itself.
      int nearest = -1;
      float best = std::numeric_limits<float>::infinity();
      for (int q = 0; q < rows; ++q) {
        if (own[q].empty()) continue;
        const float d = row_distances(r, q);
        if (nearest < 0 || d < best) {
          best = d;
          nearest = q;
        }
      }
      chosen = &own[nearest];
      ++local.neighbor_fallback;
    }
    double sum = 0.0;
    for (const auto& [label, value] : *chosen) sum += value;
    for (const auto& [label, value] : *chosen) {
      result.labels.push_back(label);
      result.values.push_back(value / sum);
    }
    result.offsets.push_back(static_cast<int>(result.labels.size()));
  }
  if (counts != nullptr) {
    counts->soft_fallback += local.soft_fallback;
    counts->neighbor_fallback += local.neighbor_fallback;
    counts->capped += local.capped;
  }
  return result;
}

JointCandidates PointMapCandidates(const PointMap& map) {
  JointCandidates result;
  result.offsets.reserve(map.size() + 1);
  for (const int label : map) {
    if (label != kUnmapped) {
      result.labels.push_back(label);
      result.values.push_back(1.0);
    }
    result.offsets.push_back(static_cast<int>(result.labels.size()));
  }
  return result;
}

}  // namespace cmaps::sync_internal
