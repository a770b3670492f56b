// Eq 14 edge weights; see the header for the decisions.
#include "cmaps/network/edge_weights.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace cmaps {

absl::StatusOr<std::vector<float>> MapEdgeWeights(const Eigen::MatrixXf& source_distances,
                                                  const KnnGraph& source_neighbors,
                                                  const Eigen::MatrixXf& target_distances,
                                                  const PointMap& map, double hop_cost) {
  const int ms = static_cast<int>(source_distances.rows());
  const int mt = static_cast<int>(target_distances.rows());
  if (source_distances.cols() != ms || target_distances.cols() != mt) {
    return absl::InvalidArgumentError("distance matrices must be square");
  }
  if (source_neighbors.num_points() != ms) {
    return absl::InvalidArgumentError(absl::StrCat(
        "kNN graph has ", source_neighbors.num_points(), " points, the source has ", ms));
  }
  if (static_cast<int>(map.size()) != ms) {
    return absl::InvalidArgumentError(absl::StrCat(
        "map has ", map.size(), " entries, the source has ", ms, " samples"));
  }
  if (!(hop_cost >= 0.0) || !std::isfinite(hop_cost)) {
    return absl::InvalidArgumentError("hop_cost must be finite and >= 0");
  }
  for (int s = 0; s < ms; ++s) {
    if (map[s] != kUnmapped && (map[s] < 0 || map[s] >= mt)) {
      return absl::InvalidArgumentError(absl::StrCat("map image ", map[s], " of sample ",
                                                     s, " is outside [0, ", mt, ")"));
    }
  }
  const int k = source_neighbors.k();
  std::vector<float> weights(ms, std::numeric_limits<float>::infinity());
  std::vector<int> points(k + 1);
  double fallback = -1.0;  // largest distance of T, computed when first needed
  for (int s = 0; s < ms; ++s) {
    if (map[s] == kUnmapped) continue;
    int count = 0;
    points[count++] = s;
    for (int n : source_neighbors.neighbors(s)) {
      if (map[n] != kUnmapped) points[count++] = n;
    }
    double sum = 0.0;
    int64_t pairs = 0;
    for (int a = 0; a < count; ++a) {
      const int pa = points[a];
      const int ta = map[pa];
      for (int b = a + 1; b < count; ++b) {
        const int pb = points[b];
        sum += std::abs(source_distances(pa, pb) - target_distances(ta, map[pb]));
        ++pairs;
      }
    }
    double distortion;
    if (pairs > 0) {
      distortion = sum / static_cast<double>(pairs);
    } else {
      if (fallback < 0.0) fallback = mt > 0 ? target_distances.maxCoeff() : 0.0;
      distortion = fallback;
    }
    weights[s] = static_cast<float>(distortion + hop_cost);
  }
  return weights;
}

}  // namespace cmaps
