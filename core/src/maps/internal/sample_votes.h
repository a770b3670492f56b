// Vote tally that turns vertex correspondences into one image per source sample
// (the snapping rule documented in cmaps/maps/vertex_map.h). Memory is one small
// candidate list per source sample that received a vote: bounded by the distinct
// (source sample, target sample) pairs, never by the number of rows.
#ifndef CMAPS_MAPS_INTERNAL_SAMPLE_VOTES_H_
#define CMAPS_MAPS_INTERNAL_SAMPLE_VOTES_H_

#include <cstdint>
#include <vector>

#include "cmaps/maps/point_map.h"

namespace cmaps::internal {

class SampleVotes {
 public:
  explicit SampleVotes(int num_source_samples) : candidates_(num_source_samples) {}

  // One correspondence: source sample s votes for target sample t. `distance` is the
  // distance from the row's source vertex to the vertex of sample s (tie-break);
  // `order` increases with the row's position in the input (last tie-break).
  void Add(int s, int t, double distance, int64_t order);

  // The winning image of every source sample (kUnmapped without votes), and the number
  // of votes that went to losing candidates.
  PointMap Resolve(int64_t* outvoted_rows, int64_t* mapped_samples) const;

 private:
  struct Candidate {
    int target;
    int votes;
    double best_distance;
    int64_t first_order;
  };
  std::vector<std::vector<Candidate>> candidates_;
};

}  // namespace cmaps::internal

#endif  // CMAPS_MAPS_INTERNAL_SAMPLE_VOTES_H_
