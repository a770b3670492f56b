// Distance from a vertex to the vertex of a sample, used only to break vote ties when
// snapping correspondences (vertex_map.h). Euclidean in the mesh's units: a distance
// between two points, so it does not change when the shape is moved or rotated.
#ifndef CMAPS_MAPS_INTERNAL_SNAP_DISTANCE_H_
#define CMAPS_MAPS_INTERNAL_SNAP_DISTANCE_H_

#include "cmaps/shape/shape.h"

namespace cmaps::internal {

// 0 when the mesh holds no coordinates for either vertex (hand-built shapes in tests).
inline double DistanceToSample(const Shape& shape, int vertex, int sample) {
  const int sample_vertex = shape.samples[sample];
  const int n = shape.mesh.num_vertices();
  if (vertex < 0 || vertex >= n || sample_vertex < 0 || sample_vertex >= n) return 0.0;
  return (shape.mesh.vertices.row(vertex) - shape.mesh.vertices.row(sample_vertex))
      .norm();
}

}  // namespace cmaps::internal

#endif  // CMAPS_MAPS_INTERNAL_SNAP_DISTANCE_H_
