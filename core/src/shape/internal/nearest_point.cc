#include "shape/internal/nearest_point.h"

#include <algorithm>
#include <limits>

namespace cmaps::internal {

NearestPoint::NearestPoint(const Eigen::MatrixX3d& points, std::span<const int> ids)
    : points_(points), order_(ids.begin(), ids.end()) {
  nodes_.reserve(order_.size());
  root_ = Build(0, static_cast<int>(order_.size()));
}

// Median split on the axis of largest extent; returns the node index (-1 if empty).
int NearestPoint::Build(int begin, int end) {
  if (begin >= end) return -1;
  Eigen::RowVector3d lo = points_.row(order_[begin]), hi = lo;
  for (int i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_.row(order_[i]));
    hi = hi.cwiseMax(points_.row(order_[i]));
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) {
                     const double pa = points_(a, axis), pb = points_(b, axis);
                     return pa < pb || (pa == pb && a < b);
                   });
  const int node = static_cast<int>(nodes_.size());
  nodes_.push_back({order_[mid], axis});
  const int left = Build(begin, mid);
  const int right = Build(mid + 1, end);
  nodes_[node].left = left;
  nodes_[node].right = right;
  return node;
}

void NearestPoint::Search(int node, const Eigen::Vector3d& q, int* best,
                          double* best_d2) const {
  if (node < 0) return;
  const Node& n = nodes_[node];
  const double d2 = (points_.row(n.id).transpose() - q).squaredNorm();
  if (d2 < *best_d2 || (d2 == *best_d2 && n.id < *best)) {
    *best_d2 = d2;
    *best = n.id;
  }
  const double diff = q[n.axis] - points_(n.id, n.axis);
  const int near = diff <= 0.0 ? n.left : n.right;
  const int far = diff <= 0.0 ? n.right : n.left;
  Search(near, q, best, best_d2);
  if (diff * diff <= *best_d2) Search(far, q, best, best_d2);
}

int NearestPoint::Nearest(const Eigen::Vector3d& q) const {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  Search(root_, q, &best, &best_d2);
  return best;
}

}  // namespace cmaps::internal
