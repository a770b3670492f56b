// Splitting an obtuse angle for fast marching (Kimmel & Sethian 1998): the
// faces beyond the edge opposite the obtuse vertex T are unfolded into T's plane until
// a mesh vertex V falls inside the section of directions that splits the angle at T
// into two non-obtuse ones. The caller then updates T from (P, V) and (V, Q).
#ifndef CMAPS_SHAPE_INTERNAL_OBTUSE_SPLIT_H_
#define CMAPS_SHAPE_INTERNAL_OBTUSE_SPLIT_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace cmaps::internal {

// Faces around each undirected edge, for walking across an edge.
class EdgeFaces {
 public:
  // Faces with a repeated vertex id are left out.
  explicit EdgeFaces(const Eigen::MatrixX3i& faces);
  // The face other than `face` on edge (a, b) when exactly two faces share the edge;
  // -1 on a boundary or non-manifold edge.
  int Across(int a, int b, int face) const;

 private:
  static uint64_t Key(int a, int b);
  std::vector<std::pair<uint64_t, int>> entries_;  // sorted by key
};

struct VirtualVertex {
  int vertex = -1;
  // In the plane of the unfolding: T at (0, 0), P on the positive x axis, Q above it.
  Eigen::Vector2d position;
};

// For the corner `corner` (0..2) of face `face`, T = faces(face, corner), P and Q the
// next two: when the angle at T is obtuse, the first vertex found in the splitting
// section within `max_unfoldings` faces. nullopt when the walk meets a boundary or a
// non-manifold edge, a degenerate face, or comes back to T, P or Q.
std::optional<VirtualVertex> FindVirtualVertex(const Eigen::MatrixX3d& vertices,
                                               const Eigen::MatrixX3i& faces,
                                               const EdgeFaces& edge_faces, int face,
                                               int corner, int max_unfoldings);

}  // namespace cmaps::internal

#endif  // CMAPS_SHAPE_INTERNAL_OBTUSE_SPLIT_H_
