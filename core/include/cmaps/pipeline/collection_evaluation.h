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
// and, on request (CollectionEvaluationOptions::dense_vertex_maps), two more:
//   consistent dense  phi_ij made dense on every vertex (pipeline/dense_maps.h) and
//                evaluated at every template point's own vertex, no snapping
//   initial dense     the initial maps made dense the same way (so that initial and
//                consistent maps are also compared without the snapping floor)
//
// The dense row's geodesic fields are solved from the ground-truth vertices b = gt_j[k]
// (and their mirrors) rather than from the images T(a), so a target costs one solve per
// distinct ground-truth vertex (K, shared by every source) instead of one per distinct
// image (up to #V_j per source); fast-marching distances are symmetric up to the
// discretisation (well under 1% at 5k vertices, shape/geodesic_distance.h).
#ifndef CMAPS_PIPELINE_COLLECTION_EVALUATION_H_
#define CMAPS_PIPELINE_COLLECTION_EVALUATION_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/eval/error_summary.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_maps.h"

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
  MapSetAccuracy consistent_dense;  // num_pairs 0 unless dense_vertex_maps
  MapSetAccuracy initial_dense;     // the initial maps made dense the same way (same
                                    // pairs as `initial`); num_pairs 0 as above
  int composition_base = -1;        // shape index of the best single base
  std::string Report(std::span<const Shape> shapes) const;  // a small table
};

struct CollectionEvaluationOptions {
  // Also the consistent and the initial maps made dense (every shape's spectrum, one
  // dense map per ordered pair and per initial map, K geodesic solves per shape and
  // set; the figures below are for the consistent maps alone). The 12-shape default
  // collection (M = 512, K = 1000, 1.5k-5k vertices): 52 s on 2 busy cores, against a few
  // seconds for the sample rows; mean error 0.0192 dense against 0.0354 snapped to
  // samples.
  bool dense_vertex_maps = false;
  DenseMapsOptions dense;  // the matcher's spectra, ZoomOut to 100, 2 threads
  // The sample rows over the maps into at most this many target shapes, drawn uniformly
  // with target_seed (every source for each), for collections too large for all n^2
  // pairs: a target costs M geodesic solves. 0: every target. The dense rows are not
  // affected.
  int max_targets = 0;
  uint64_t target_seed = 1;
  absl::Status Validate() const;
};

// `ground_truth[i]` belongs to collection.shapes[i]. Needs collection.maps (with its
// base_maps for the composition; without them `composition` stays empty). `progress`
// (may be null) sees the dense stages ("spectra", "dense maps") and may cancel them.
absl::StatusOr<CollectionAccuracy> EvaluateCollection(
    const BuiltCollection& collection, std::span<const ShapeGroundTruth> ground_truth,
    const CollectionEvaluationOptions& options = {}, ProgressSink* progress = nullptr);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_COLLECTION_EVALUATION_H_
