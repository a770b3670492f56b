// Vote tally for snapping vertex correspondences to samples (see sample_votes.h).
#include "maps/internal/sample_votes.h"

#include <algorithm>

namespace cmaps::internal {

void SampleVotes::Add(int s, int t, double distance, int64_t order) {
  std::vector<Candidate>& list = candidates_[s];
  for (Candidate& c : list) {
    if (c.target == t) {
      ++c.votes;
      c.best_distance = std::min(c.best_distance, distance);
      c.first_order = std::min(c.first_order, order);
      return;
    }
  }
  list.push_back({t, 1, distance, order});
}

PointMap SampleVotes::Resolve(int64_t* outvoted_rows, int64_t* mapped_samples) const {
  PointMap map(candidates_.size(), kUnmapped);
  int64_t outvoted = 0;
  int64_t mapped = 0;
  for (size_t s = 0; s < candidates_.size(); ++s) {
    const std::vector<Candidate>& list = candidates_[s];
    if (list.empty()) continue;
    const Candidate* best = &list.front();
    int64_t total = 0;
    for (const Candidate& c : list) {
      total += c.votes;
      const bool better =
          c.votes > best->votes ||
          (c.votes == best->votes && (c.best_distance < best->best_distance ||
                                      (c.best_distance == best->best_distance &&
                                       c.first_order < best->first_order)));
      if (better) best = &c;
    }
    map[s] = best->target;
    outvoted += total - best->votes;
    ++mapped;
  }
  if (outvoted_rows != nullptr) *outvoted_rows += outvoted;
  if (mapped_samples != nullptr) *mapped_samples += mapped;
  return map;
}

}  // namespace cmaps::internal
