// A triangle mesh as cmaps holds it: plain vertex and face arrays whose ids are the
// ids of the input file, so every vertex id cmaps reports refers to the user's file.
#ifndef CMAPS_MESH_TRIANGLE_MESH_H_
#define CMAPS_MESH_TRIANGLE_MESH_H_

#include <Eigen/Core>
#include <string>

namespace cmaps {

struct TriangleMesh {
  std::string name;           // the file stem, e.g. "tr_reg_000"
  Eigen::MatrixX3d vertices;  // #V by 3, in the file's units
  Eigen::MatrixX3i faces;     // #F by 3, 0-based ids into `vertices`

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
};

// Area of face f (half the norm of the edge cross product).
double FaceArea(const TriangleMesh& mesh, int f);

// Sum of the face areas.
double SurfaceArea(const TriangleMesh& mesh);

}  // namespace cmaps

#endif  // CMAPS_MESH_TRIANGLE_MESH_H_
