// Edge weights of the hub-and-spoke correspondence network G (Sec. 5.2, eq 14): how much
// a point-to-point map distorts distances around the point an edge leaves from.
//
// For the map m: S -> T and the edge (s, m(s)) of G,
//
//   omega(s, m(s)) = hop_cost + (1 / |P(s)|) sum_{{s', s''} in P(s)}
//                                  |d_S(s', s'') - d_T(m(s'), m(s''))|
//
// where P(s) are the unordered pairs of distinct points of {s} u N(s) whose images are
// both mapped, and N(s) are the k = 32 nearest samples of s. Decisions:
//   - "the appropriate map" of eq 14 is the map the edge comes from: the neighbours of a
//     base point u are carried by X_bj for the edge (u, X_bj(u)), the neighbours of a
//     point s of S_j by Y_jb for the edge (s, Y_jb(s)).
//   - s itself is part of the neighbourhood. With N(s) alone the sum would not involve
//     the edge's head t = m(s) at all; with s included the pairs (s, s') measure where t
//     sits relative to the images of the neighbours.
//   - The sum is divided by the number of pairs (a mean absolute distortion, in the units
//     of Shape::distances), so weights of shapes with different M (k clamped to M - 1)
//     or with unmapped neighbours stay comparable. Only shortest paths use the weights.
//   - hop_cost > 0 keeps every weight strictly positive: a perfect (isometric) map would
//     otherwise give zero-weight edges, and among equally distorted routes the one with
//     fewer maps wins.
//   - An unmapped s has no edge (weight +inf). An s whose pairs are all unmapped gets the
//     largest distance of T as its distortion (a pessimistic, finite weight).
#ifndef CMAPS_NETWORK_EDGE_WEIGHTS_H_
#define CMAPS_NETWORK_EDGE_WEIGHTS_H_

#include <Eigen/Core>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/knn_graph.h"

namespace cmaps {

// weights[s] = omega(s, map[s]) (float, +inf where map[s] is kUnmapped).
//   source_distances: M_S by M_S; source_neighbors: kNN graph over the same M_S samples.
//   target_distances: M_T by M_T; map: M_S entries in [0, M_T) or kUnmapped.
// InvalidArgument when the sizes or images do not fit, or hop_cost is negative or not
// finite.
absl::StatusOr<std::vector<float>> MapEdgeWeights(const Eigen::MatrixXf& source_distances,
                                                  const KnnGraph& source_neighbors,
                                                  const Eigen::MatrixXf& target_distances,
                                                  const PointMap& map, double hop_cost);

}  // namespace cmaps

#endif  // CMAPS_NETWORK_EDGE_WEIGHTS_H_
