// kNN graphs over a shape's samples; see knn_graph.h.
#include "cmaps/shape/knn_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmaps {

KnnGraph::KnnGraph(const Eigen::MatrixXf& distances, int k) {
  // A non-square matrix is no distance matrix: the graph stays empty.
  if (distances.rows() != distances.cols() || distances.rows() == 0) return;
  num_points_ = static_cast<int>(distances.rows());
  k_ = std::clamp(k, 0, num_points_ - 1);
  ids_.resize(static_cast<size_t>(num_points_) * k_);
  if (k_ == 0) return;
  std::vector<int> others(num_points_ - 1);
  for (int s = 0; s < num_points_; ++s) {
    // NaN sorts last (as +inf), so the order stays a strict weak ordering.
    auto key = [&](int t) {
      const float d = distances(s, t);
      return std::isnan(d) ? std::numeric_limits<float>::infinity() : d;
    };
    int i = 0;
    for (int t = 0; t < num_points_; ++t) {
      if (t != s) others[i++] = t;
    }
    std::partial_sort(others.begin(), others.begin() + k_, others.end(),
                      [&](int a, int b) {
                        const float da = key(a), db = key(b);
                        return da < db || (da == db && a < b);
                      });
    std::copy(others.begin(), others.begin() + k_,
              ids_.begin() + static_cast<size_t>(s) * k_);
  }
}

}  // namespace cmaps
