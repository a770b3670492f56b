// Sparse keypoint initial maps made from ground truth, for issue 13's experiments:
// every shape carries the same K keypoints (template points chosen by farthest-point
// sampling on the first shape, then carried to every shape by its ground truth), and
// every selected ordered pair (i, j) gets K correspondences keypoint k of i -> keypoint
// k of j, the way a feature matcher or a landmark tool delivers them. Corruption, per
// map and seeded from (seed, i, j) so that a map does not change when others are added:
//   - a fraction flip_fraction of the maps (exactly round(f * #pairs), chosen at
//     random) maps keypoint k to the keypoint of j nearest the MIRROR image of keypoint
//     k (the left-right flip intrinsic descriptors cannot tell apart);
//   - exactly round(random_fraction * K) rows of every map get a target keypoint drawn
//     uniformly among the other K - 1 keypoints of j (a matcher's outliers are
//     keypoints too).
// Pairs: all ordered pairs, or a seeded random graph of valence about `degree`
// (maps/pair_selection.h).
//
// Evaluation (the ../shared/data protocol): a keypoint map is extended to every source
// vertex by snapping the vertex to its geodesically nearest keypoint, and scored at
// every template point by the geodesic error on the target over sqrt(area). Exact maps
// thus score the floor of K keypoints, not 0.
#ifndef CMAPS_BENCH_SPARSE_KEYPOINT_MAPS_H_
#define CMAPS_BENCH_SPARSE_KEYPOINT_MAPS_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/eval/error_summary.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/maps/vertex_map.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "cmaps/shape/shape.h"

namespace cmaps::bench {

// The keypoints of a collection and what evaluating keypoint maps needs.
struct KeypointCollection {
  int num_keypoints = 0;                           // K
  std::vector<int> template_points;                // K template point ids
  std::vector<std::vector<int>> keypoints;         // [i][k]: vertex of keypoint k on i
  std::vector<std::vector<int>> mirrored;          // [i][k]: keypoint of i nearest the
                                                   // mirror image of keypoint k; empty
                                                   // when i has no mirrored ground truth
  std::vector<std::vector<int>> nearest_keypoint;  // [i][v]: geodesic Voronoi cell
  // [i]: K x #V_i geodesic distances (file units) from every keypoint of i.
  std::vector<Eigen::MatrixXf> keypoint_distances;
};

// Chooses K template points by geodesic farthest-point sampling over the template
// vertices of meshes[0] and carries them to every shape. Fails on K outside
// [2, template size], mismatched sizes, or a ground truth whose vertices are outside
// its mesh.
absl::StatusOr<KeypointCollection> MakeKeypointCollection(
    std::span<const TriangleMesh> meshes, std::span<const ShapeGroundTruth> truth,
    int num_keypoints);

struct KeypointMapsOptions {
  double random_fraction = 0.0;  // in [0, 1]: rows per map with a random target
  double flip_fraction = 0.0;    // in [0, 1]: maps through the mirrored keypoints
  int degree = 0;                // 0: all ordered pairs; K: valence-K random graph
  uint64_t seed = 1;
  absl::Status Validate() const;
};

// A map between the keypoints of two shapes: image[k] is the keypoint of `target`
// that keypoint k of `source` maps to (-1: none).
struct KeypointMap {
  int source = 0;
  int target = 0;
  std::vector<int> image;
};

struct KeypointMapsSummary {
  int maps = 0;
  int flipped_maps = 0;
  int64_t random_rows = 0;
  std::string BriefReport() const;
};

// The corrupted keypoint maps over the selected pairs, sorted by (source, target).
// Fails on bad options, fewer than 2 shapes, or flips asked for a collection without
// mirrored ground truth.
absl::StatusOr<std::vector<KeypointMap>> MakeKeypointMaps(
    const KeypointCollection& keypoints, const KeypointMapsOptions& options,
    KeypointMapsSummary* summary = nullptr);

// The same maps as vertex correspondences (what the CSV holds and cmaps reads).
std::vector<VertexMap> ToVertexMaps(const KeypointCollection& keypoints,
                                    std::span<const KeypointMap> maps);

struct KeypointMapsAccuracy {
  int num_pairs = 0;
  ErrorSummary plain;
  ErrorSummary symmetric;  // flip-tolerant; count 0 without mirrored ground truth
};

// The protocol above over `maps` (every map's pair once).
absl::StatusOr<KeypointMapsAccuracy> EvaluateKeypointMaps(
    std::span<const Shape> shapes, std::span<const ShapeGroundTruth> truth,
    const KeypointCollection& keypoints, std::span<const KeypointMap> maps);

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_SPARSE_KEYPOINT_MAPS_H_
