// Nearest point queries (Euclidean) among a subset of a shape's vertices: a small
// kd-tree, used to give vertices off the main component the sample of their nearest
// main-component vertex.
#ifndef CMAPS_SHAPE_INTERNAL_NEAREST_POINT_H_
#define CMAPS_SHAPE_INTERNAL_NEAREST_POINT_H_

#include <Eigen/Core>
#include <span>
#include <vector>

namespace cmaps::internal {

class NearestPoint {
 public:
  // `points` is #V by 3; the tree holds the rows listed in `ids` (non-empty, in range).
  NearestPoint(const Eigen::MatrixX3d& points, std::span<const int> ids);

  // The id (row of `points`) nearest to q; ties go to the smaller id.
  int Nearest(const Eigen::Vector3d& q) const;

 private:
  struct Node {
    int id;         // point at this node
    int axis;       // split axis
    int left = -1;  // child node indices, -1 for none
    int right = -1;
  };
  int Build(int begin, int end);
  void Search(int node, const Eigen::Vector3d& q, int* best, double* best_d2) const;

  const Eigen::MatrixX3d& points_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace cmaps::internal

#endif  // CMAPS_SHAPE_INTERNAL_NEAREST_POINT_H_
