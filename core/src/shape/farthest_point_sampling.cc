// Farthest-point sampling; see farthest_point_sampling.h.
#include "cmaps/shape/farthest_point_sampling.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kTieTolerance = 1e-9;

// The candidate with the largest value (+inf counts as largest), ties within a
// relative kTieTolerance to the smaller id; -1 if every candidate is taken. Candidates
// are sorted, so the first within tolerance has the smallest id.
int FarthestCandidate(const Eigen::VectorXd& value, const std::vector<int>& candidates,
                      const std::vector<char>& taken) {
  double best = -1.0;
  for (int v : candidates) {
    if (!taken[v]) best = std::max(best, value[v]);
  }
  if (best < 0.0) return -1;
  const double threshold = best == kInfinity ? kInfinity : best * (1.0 - kTieTolerance);
  for (int v : candidates) {
    if (!taken[v] && value[v] >= threshold) return v;
  }
  return -1;
}

absl::StatusOr<std::vector<int>> SortedCandidates(std::span<const int> candidates,
                                                  int num_vertices) {
  if (candidates.empty()) {
    return absl::InvalidArgumentError("farthest-point sampling needs a candidate vertex");
  }
  std::vector<int> sorted(candidates.begin(), candidates.end());
  for (int v : sorted) {
    if (v < 0 || v >= num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrFormat("candidate vertex %d outside [0, %d)", v, num_vertices));
    }
  }
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  return sorted;
}

// The loop shared by both metrics. `field_from(v, out)` writes the full distance field
// of v (used once, for the start); `relax(v, label, result)` lowers
// result->nearest_distance / nearest_sample with the field of sample `label` at v.
template <typename FieldFrom, typename Relax>
FarthestPointSamples Sample(int num_vertices, const std::vector<int>& candidates,
                            int num_samples, FieldFrom field_from, Relax relax) {
  FarthestPointSamples result;
  result.nearest_sample.assign(num_vertices, -1);
  result.nearest_distance = Eigen::VectorXd::Constant(num_vertices, kInfinity);
  std::vector<char> taken(num_vertices, 0);
  const int m = std::min<int>(num_samples, static_cast<int>(candidates.size()));
  result.samples.reserve(m);

  Eigen::VectorXd start_field;
  field_from(candidates.front(), &start_field);
  int next = FarthestCandidate(start_field, candidates, taken);
  while (next >= 0 && static_cast<int>(result.samples.size()) < m) {
    const int label = static_cast<int>(result.samples.size());
    result.samples.push_back(next);
    taken[next] = 1;
    relax(next, label, &result);
    next = FarthestCandidate(result.nearest_distance, candidates, taken);
  }
  for (int v : candidates) {
    result.covering_radius = std::max(result.covering_radius, result.nearest_distance[v]);
  }
  return result;
}

}  // namespace

absl::Status FarthestPointSamplingOptions::Validate() const {
  if (num_samples < 1) {
    return absl::InvalidArgumentError(
        absl::StrFormat("num_samples must be at least 1, got %d", num_samples));
  }
  return absl::OkStatus();
}

absl::StatusOr<FarthestPointSamples> GeodesicFarthestPointSampling(
    const GeodesicDistance& geodesic, std::span<const int> candidates,
    const FarthestPointSamplingOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  absl::StatusOr<std::vector<int>> sorted =
      SortedCandidates(candidates, geodesic.num_vertices());
  if (!sorted.ok()) return sorted.status();
  GeodesicDistance::Workspace ws;
  return Sample(
      geodesic.num_vertices(), *sorted, options.num_samples,
      [&](int v, Eigen::VectorXd* field) {
        const int src[1] = {v};
        geodesic.DistancesFrom(src, field, &ws);
      },
      [&](int v, int label, FarthestPointSamples* r) {
        geodesic.RelaxNearest(v, label, &r->nearest_distance, &r->nearest_sample, &ws);
      });
}

absl::StatusOr<FarthestPointSamples> EuclideanFarthestPointSampling(
    const Eigen::MatrixX3d& points, std::span<const int> candidates,
    const FarthestPointSamplingOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (!points.allFinite()) {
    return absl::InvalidArgumentError("a point has a non-finite coordinate");
  }
  const int n = static_cast<int>(points.rows());
  absl::StatusOr<std::vector<int>> sorted = SortedCandidates(candidates, n);
  if (!sorted.ok()) return sorted.status();
  auto distance = [&](int a, int b) { return (points.row(a) - points.row(b)).norm(); };
  return Sample(
      n, *sorted, options.num_samples,
      [&](int v, Eigen::VectorXd* field) {
        field->resize(n);
        for (int u = 0; u < n; ++u) (*field)[u] = distance(v, u);
      },
      [&](int v, int label, FarthestPointSamples* r) {
        for (int u = 0; u < n; ++u) {
          const double d = distance(v, u);
          if (d < r->nearest_distance[u]) {
            r->nearest_distance[u] = d;
            r->nearest_sample[u] = label;
          }
        }
      });
}

}  // namespace cmaps
