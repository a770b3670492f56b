// Leordeanu-Hebert weights of a partial map's correspondences; see the header.
#include "cmaps/sync/correspondence_consistency.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"

namespace cmaps {

absl::StatusOr<std::vector<double>> CorrespondenceConsistency(const InitialMap& map,
                                                              const Shape& source,
                                                              const Shape& target,
                                                              double sigma,
                                                              int iterations) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    return absl::InvalidArgumentError("sigma must be positive and finite");
  }
  if (iterations < 1) return absl::InvalidArgumentError("iterations must be >= 1");
  const int ms = source.num_samples();
  const int mt = target.num_samples();
  if (static_cast<int>(map.map.size()) != ms || source.distances.rows() != ms ||
      target.distances.rows() != mt) {
    return absl::InvalidArgumentError(
        absl::StrCat("map ", map.source, " -> ", map.target, " does not fit its shapes"));
  }
  std::vector<int> rows;
  for (int s = 0; s < ms; ++s) {
    const int t = map.map[s];
    if (t == kUnmapped) continue;
    if (t < 0 || t >= mt) return absl::InvalidArgumentError("image out of range");
    rows.push_back(s);
  }
  std::vector<double> weights(ms, 0.0);
  const int r_count = static_cast<int>(rows.size());
  if (r_count < 3) {
    for (const int s : rows) weights[s] = 1.0;
    return weights;
  }
  // A of the header, dense R x R (R is the number of keypoints, a few hundred).
  const double inverse = 1.0 / (2.0 * sigma * sigma);
  Eigen::MatrixXd affinity(r_count, r_count);
  for (int a = 0; a < r_count; ++a) {
    affinity(a, a) = 0.0;
    for (int b = a + 1; b < r_count; ++b) {
      const double gap = source.distances(rows[a], rows[b]) -
                         target.distances(map.map[rows[a]], map.map[rows[b]]);
      affinity(a, b) = affinity(b, a) = std::exp(-gap * gap * inverse);
    }
  }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(r_count);
  for (int i = 0; i < iterations; ++i) {
    Eigen::VectorXd next = affinity * w;
    const double norm = next.maxCoeff();
    if (!(norm > 0.0)) break;  // no two correspondences agree: keep the uniform vector
    w = next / norm;
  }
  w /= std::max(w.maxCoeff(), 1e-300);
  for (int a = 0; a < r_count; ++a) weights[rows[a]] = w[a];
  return weights;
}

}  // namespace cmaps
