// k-nearest-neighbour graphs over the samples of one shape, taken from its M x M
// distance matrix. The paper uses k = 18 (sharpening target, Sec. 3.2), k = 6
// (neighbour preservation, eqs 6, 11, 17) and k = 32 (edge weights, eq 14).
#ifndef CMAPS_SHAPE_KNN_GRAPH_H_
#define CMAPS_SHAPE_KNN_GRAPH_H_

#include <Eigen/Core>
#include <span>
#include <vector>

namespace cmaps {

// Directed kNN graph: neighbors(s) are the k samples nearest to s (s itself excluded),
// sorted by increasing distance, ties broken by smaller id.
class KnnGraph {
 public:
  KnnGraph() = default;
  // `distances` is M by M. k is clamped to M - 1.
  KnnGraph(const Eigen::MatrixXf& distances, int k);

  int num_points() const { return num_points_; }
  int k() const { return k_; }
  std::span<const int> neighbors(int s) const {
    return {ids_.data() + static_cast<size_t>(s) * k_, static_cast<size_t>(k_)};
  }
  int num_edges() const { return num_points_ * k_; }

 private:
  int num_points_ = 0;
  int k_ = 0;
  std::vector<int> ids_;  // num_points_ * k_, row-major
};

}  // namespace cmaps

#endif  // CMAPS_SHAPE_KNN_GRAPH_H_
