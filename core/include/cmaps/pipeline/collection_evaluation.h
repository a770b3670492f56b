// Accuracy of a built collection against ground truth, the protocol of
// ../shared/data/README.md: for every ordered pair (i, j) and every template point k,
// the geodesic error on S_j between the image of gt_i[k] and gt_j[k], over sqrt(area).
// Maps defined on samples are evaluated by snapping each source vertex to its nearest
// sample (the paper's protocol, Sec. 6.1).
//
// Three sets of maps are compared on the same pairs:
//   initial      the initial maps of M_init (only the pairs that have one)
//   consistent   phi_ij of the network (eq 15), every ordered pair
//   composition  the simple alternative: X_bj o Y_ib through a single base b, for the
//                base whose composed maps score best (an optimistic choice, made with
//                the ground truth), every ordered pair
#ifndef CMAPS_PIPELINE_COLLECTION_EVALUATION_H_
#define CMAPS_PIPELINE_COLLECTION_EVALUATION_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/eval/error_summary.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/pipeline/build_pipeline.h"

namespace cmaps {

struct MapSetAccuracy {
  int num_pairs = 0;
  ErrorSummary plain;
  ErrorSummary symmetric;  // min over the ground truth and its mirror; count 0 if none
};

struct CollectionAccuracy {
  MapSetAccuracy initial;
  MapSetAccuracy consistent;
  MapSetAccuracy composition;
  int composition_base = -1;  // shape index of the best single base
  std::string Report(std::span<const Shape> shapes) const;  // a small table
};

// `ground_truth[i]` belongs to collection.shapes[i]. Needs collection.maps (with its
// base_maps for the composition; without them `composition` stays empty).
absl::StatusOr<CollectionAccuracy> EvaluateCollection(
    const BuiltCollection& collection, std::span<const ShapeGroundTruth> ground_truth);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_COLLECTION_EVALUATION_H_
