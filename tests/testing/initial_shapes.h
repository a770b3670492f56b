// Shapes for the initial/ tests, built in code: a bilaterally symmetric (x -> -x) but
// otherwise asymmetric blob, its rigidly moved / scaled / re-ordered / mirrored copies,
// and a Shape around a mesh with Euclidean farthest-point samples (the tests check the
// matcher, not the sampling of the shape area).
#ifndef CMAPS_TESTS_TESTING_INITIAL_SHAPES_H_
#define CMAPS_TESTS_TESTING_INITIAL_SHAPES_H_

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "cmaps/shape/shape.h"
#include "testing/meshes.h"

namespace cmaps::test {

// A subdivided octahedron (symmetric under x -> -x as a mesh) deformed by a function
// of (x^2, y, z): the only isometries are the identity and the mirror x -> -x.
inline TriangleMesh SymmetricBlob(int levels = 4) {
  TriangleMesh mesh = OctahedronSphere(levels, "blob");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double x = mesh.vertices(v, 0), y = mesh.vertices(v, 1),
                 z = mesh.vertices(v, 2);
    const double r = 1.0 + 0.25 * y + 0.15 * z + 0.3 * x * x + 0.2 * y * z;
    mesh.vertices.row(v) << 0.8 * x * r, 1.7 * y * r, 1.1 * z * r;
  }
  return mesh;
}

// mirror_partner[v]: the vertex at the mirror position (-x, y, z).
inline std::vector<int> MirrorPartners(const TriangleMesh& mesh) {
  std::vector<int> out(mesh.num_vertices(), -1);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    Eigen::RowVector3d p = mesh.vertices.row(v);
    p.x() = -p.x();
    double best = std::numeric_limits<double>::infinity();
    for (int u = 0; u < mesh.num_vertices(); ++u) {
      const double d = (mesh.vertices.row(u) - p).squaredNorm();
      if (d < best) {
        best = d;
        out[v] = u;
      }
    }
  }
  return out;
}

// The mesh rotated, scaled, translated, optionally mirrored (x -> -x before the
// motion, face winding kept as in the file), with its vertices re-ordered: new vertex
// permutation[v] is old vertex v.
inline TriangleMesh MovedCopy(const TriangleMesh& mesh, bool mirror, double scale,
                              std::vector<int>* permutation, unsigned seed = 7) {
  const int n = mesh.num_vertices();
  permutation->resize(n);
  std::iota(permutation->begin(), permutation->end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(permutation->begin(), permutation->end(), rng);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
       Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  TriangleMesh out;
  out.name = mesh.name + (mirror ? "_mirrored" : "_moved");
  out.vertices.resize(n, 3);
  for (int v = 0; v < n; ++v) {
    Eigen::Vector3d p = mesh.vertices.row(v).transpose();
    if (mirror) p.x() = -p.x();
    out.vertices.row((*permutation)[v]) =
        (scale * (rotation * p) + Eigen::Vector3d(3, -1, 2)).transpose();
  }
  out.faces.resize(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) out.faces(f, k) = (*permutation)[mesh.faces(f, k)];
  }
  return out;
}

// A Shape with M Euclidean farthest-point samples (from vertex `first`), Euclidean
// distances in units of sqrt(area) and nearest-sample cells.
inline Shape MakeShape(TriangleMesh mesh, int num_samples, int first = 0) {
  Shape shape;
  shape.name = mesh.name;
  shape.metric = Metric::kEuclidean;
  shape.area = SurfaceArea(mesh);
  shape.scale = std::sqrt(shape.area);
  const int n = mesh.num_vertices();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  shape.vertex_to_sample.assign(n, -1);
  int next = first;
  for (int s = 0; s < num_samples; ++s) {
    shape.samples.push_back(next);
    for (int v = 0; v < n; ++v) {
      const double d = (mesh.vertices.row(v) - mesh.vertices.row(next)).norm();
      if (d < nearest[v]) {
        nearest[v] = d;
        shape.vertex_to_sample[v] = s;
      }
    }
    next = static_cast<int>(std::max_element(nearest.begin(), nearest.end()) -
                            nearest.begin());
  }
  shape.distances.resize(num_samples, num_samples);
  for (int a = 0; a < num_samples; ++a) {
    for (int b = 0; b < num_samples; ++b) {
      shape.distances(a, b) = static_cast<float>(
          (mesh.vertices.row(shape.samples[a]) - mesh.vertices.row(shape.samples[b]))
              .norm() /
          shape.scale);
    }
  }
  shape.max_distance = shape.distances.maxCoeff();
  shape.mesh = std::move(mesh);
  return shape;
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_INITIAL_SHAPES_H_
