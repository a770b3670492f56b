// Ground-truth errors of one map S -> T, the protocol of ../shared/data/README.md
// (Kim et al. 2011; the paper's Sec. 6, "Evaluation protocol"): for every template
// point k with a = gt_S[k] and b = gt_T[k], the error is d_T(T(a), b) / sqrt(area(T)),
// d_T the geodesic distance on T. The symmetric-flip-tolerant error
// min(d_T(T(a), b), d_T(T(a), b_mirror)) is reported beside it, never instead of it.
#ifndef CMAPS_EVAL_MAP_EVALUATION_H_
#define CMAPS_EVAL_MAP_EVALUATION_H_

#include <Eigen/Core>
#include <functional>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/eval/ground_truth.h"

namespace cmaps {

// Geodesic distances on the target from one target vertex to every target vertex: a
// vector of #V_T entries in the target's file units (the units of its vertex
// coordinates), +infinity where unreachable. Called once per distinct image vertex,
// e.g. [&](int v) { return geodesics.DistancesFrom(std::span<const int>(&v, 1)); }.
using TargetDistanceFn = std::function<Eigen::VectorXd(int target_vertex)>;

struct MapErrors {
  // K entries, one per template point: d_T(T(a), b) / sqrt(area(T)); +infinity where
  // a is unmapped (a negative image) or T(a) cannot reach b.
  std::vector<double> errors;
  // K entries, min over b and b_mirror (same units); empty when the target has no
  // mirrored ground truth.
  std::vector<double> symmetric_errors;
  int num_unmapped = 0;         // template points whose source vertex has no image
  int num_distance_solves = 0;  // calls made to the distance callable
};

// `source_to_target`: #V_S entries, the target vertex of every source vertex (or a
// negative value for unmapped). Both ground truths must have the same number K of
// template points; `target_sqrt_area` > 0 in the target's file units. The calls to
// `target_distances_from` are grouped by distinct image vertex T(a), so a map whose
// images are M samples costs at most M solves whatever K is.
// Fails (InvalidArgument) on ids out of range, K mismatch, a bad area, or a distance
// vector of the wrong size or with negative / NaN entries.
absl::StatusOr<MapErrors> EvaluateVertexMap(
    std::span<const int> source_to_target, const ShapeGroundTruth& source_gt,
    const ShapeGroundTruth& target_gt, int target_num_vertices, double target_sqrt_area,
    const TargetDistanceFn& target_distances_from);

// Turns a map defined on samples into a vertex map, the paper's protocol (Sec. 6: "If
// f_1 does not lie on a sample point, we snap f_1 into its closest sample"): source
// vertex v takes the image of its nearest sample,
//   vertex_map[v] = target_samples[sample_map[vertex_to_sample[v]]].
// `vertex_to_sample`: #V_S sample indices in [0, M_S) (negative: vertex without a
// sample, left unmapped); `sample_map`: M_S entries, indices in [0, M_T) into
// `target_samples` (negative: unmapped); `target_samples`: M_T target vertex ids.
// Unmapped entries come out as -1. Fails (InvalidArgument) on an index out of range.
absl::StatusOr<std::vector<int>> SampleMapToVertexMap(
    std::span<const int> vertex_to_sample, std::span<const int> sample_map,
    std::span<const int> target_samples);

}  // namespace cmaps

#endif  // CMAPS_EVAL_MAP_EVALUATION_H_
