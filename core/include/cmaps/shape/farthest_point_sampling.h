// Farthest-point sampling (the paper's Sec. 2.1: "M = 512 samples by farthest point
// sampling"), geodesic or Euclidean. Each new sample is the candidate vertex farthest
// from the samples so far; the first is the candidate farthest from the smallest
// candidate id, so the result depends only on the mesh's connectivity and its metric,
// not on its pose. As a by-product every vertex gets its nearest sample (geodesic or
// Euclidean Voronoi cell): the minimum over the samples' distance fields, maintained as
// samples are added, with no extra solve.
//
// Guarantee (Gonzalez 1985): after M samples the covering radius (max over candidates
// of the distance to the nearest sample) is at most the smallest distance between two
// of the M samples, hence within a factor 2 of the best possible M-point covering.
//
// Ties (symmetric shapes) go to the smaller vertex id among values within a relative
// 1e-9 of the maximum, so rounding differences between poses do not change the choice.
#ifndef CMAPS_SHAPE_FARTHEST_POINT_SAMPLING_H_
#define CMAPS_SHAPE_FARTHEST_POINT_SAMPLING_H_

#include <Eigen/Core>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/shape/geodesic_distance.h"

namespace cmaps {

struct FarthestPointSamplingOptions {
  int num_samples = 512;  // M >= 1; clamped to the number of candidates
  absl::Status Validate() const;
};

struct FarthestPointSamples {
  std::vector<int> samples;          // M vertex ids, in farthest-point order
  std::vector<int> nearest_sample;   // #V: index into `samples` of the nearest sample,
                                     // -1 where no sample reaches (other components)
  Eigen::VectorXd nearest_distance;  // #V: distance to it in mesh units, +inf if none
  double covering_radius = 0.0;      // max over candidates of nearest_distance
};

// Geodesic: the distance field of each new sample is marched only where it improves
// the nearest distance (GeodesicDistance::RelaxNearest), about #V log M vertex visits
// in all instead of M #V. `candidates`: the vertices that may be sampled (e.g. the main
// component), non-empty, each in [0, #V); duplicates are ignored.
absl::StatusOr<FarthestPointSamples> GeodesicFarthestPointSampling(
    const GeodesicDistance& geodesic, std::span<const int> candidates,
    const FarthestPointSamplingOptions& options);

// Euclidean (Metric::kEuclidean): straight-line distances between the rows of `points`
// (#V by 3); nearest_sample covers every row.
absl::StatusOr<FarthestPointSamples> EuclideanFarthestPointSampling(
    const Eigen::MatrixX3d& points, std::span<const int> candidates,
    const FarthestPointSamplingOptions& options);

}  // namespace cmaps

#endif  // CMAPS_SHAPE_FARTHEST_POINT_SAMPLING_H_
