#include "cmaps/mesh/triangle_mesh.h"

#include <Eigen/Geometry>

namespace cmaps {

double FaceArea(const TriangleMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
  const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
  const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) area += FaceArea(mesh, f);
  return area;
}

}  // namespace cmaps
