// Geodesic icospheres (class I): every face of the regular icosahedron cut into f^2
// triangles and projected on the unit sphere, 10 f^2 + 2 vertices and 20 f^2 faces.
// The default collection starts its remeshing from one (in the parameter domain) and
// samples its template points on a fine one. The mirror x -> -x maps the vertex set
// onto itself.
#ifndef CMAPS_COLLECTION_INTERNAL_ICOSPHERE_H_
#define CMAPS_COLLECTION_INTERNAL_ICOSPHERE_H_

#include <Eigen/Core>
#include <array>
#include <vector>

namespace cmaps::collection_internal {

class Icosphere {
 public:
  // frequency >= 1.
  explicit Icosphere(int frequency);

  int frequency() const { return frequency_; }
  const Eigen::MatrixX3d& vertices() const { return vertices_; }  // unit vectors
  const Eigen::MatrixX3i& faces() const { return faces_; }        // outward (CCW)

 private:
  int GridVertex(int face, int i, int j) const;

  int frequency_;
  std::array<Eigen::Vector3d, 12> corners_;  // unit icosahedron vertices
  std::array<std::array<int, 3>, 20> corner_faces_;
  std::vector<int> grid_ids_;  // per face, (f+1)(f+2)/2 ids of grid point (i, j)
  Eigen::MatrixX3d vertices_;
  Eigen::MatrixX3i faces_;
};

// Vertex adjacency of a triangle mesh in compressed rows: neighbours of v are
// ids[offsets[v] .. offsets[v+1]).
struct Adjacency {
  std::vector<int> offsets;
  std::vector<int> ids;
};
Adjacency BuildAdjacency(int num_vertices, const Eigen::MatrixX3i& faces);

}  // namespace cmaps::collection_internal

#endif  // CMAPS_COLLECTION_INTERNAL_ICOSPHERE_H_
