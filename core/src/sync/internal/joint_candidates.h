// Candidate labels of the rows of X_bi and Y_ib for the joint optimisation (eq 8), with
// the feasibility fallbacks for rows that eq 8 would leave without any label.
#ifndef CMAPS_SYNC_INTERNAL_JOINT_CANDIDATES_H_
#define CMAPS_SYNC_INTERNAL_JOINT_CANDIDATES_H_

#include <Eigen/Core>
#include <vector>

#include "cmaps/maps/point_map.h"

namespace cmaps::sync_internal {

// Candidates of every row of one map, in CSR form. Within a row the labels are sorted
// by decreasing soft-map value (ties: smaller label first); `values` are the starting
// point of the relaxation and sum to 1 over each non-empty row.
struct JointCandidates {
  std::vector<int> offsets{0};  // rows + 1
  std::vector<int> labels;
  std::vector<double> values;

  int rows() const { return static_cast<int>(offsets.size()) - 1; }
  int size(int row) const { return offsets[row + 1] - offsets[row]; }
};

struct JointCandidateCounts {
  int soft_fallback = 0;      // entries, none above delta: the largest kept
  int neighbor_fallback = 0;  // no entry: the nearest row with candidates lent its own
  int capped = 0;             // more than max_candidates above delta
};

// Candidates of the rows of `soft` (rows = points of the row shape, columns = labels):
// entries > delta (at most max_candidates, the largest), else the `fallback` largest
// positive entries, else those of the nearest row (by `row_distances`, rows x rows)
// that has its own. Returns all rows empty when `soft` has no positive entry.
JointCandidates SelectJointCandidates(const SoftMap& soft,
                                      const Eigen::MatrixXf& row_distances, double delta,
                                      int fallback, int max_candidates,
                                      JointCandidateCounts* counts);

// One candidate (value 1) per mapped row of `map`; kUnmapped rows stay empty.
JointCandidates PointMapCandidates(const PointMap& map);

}  // namespace cmaps::sync_internal

#endif  // CMAPS_SYNC_INTERNAL_JOINT_CANDIDATES_H_
