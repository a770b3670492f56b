#include "transfer/mesh_view.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace cmaps::cli {
namespace {

// Rows: screen right, screen up, towards the viewer (a rotation, so the picture is
// never mirrored).
Eigen::Matrix3d ViewAxes(const Eigen::MatrixX3d& centred) {
  const Eigen::Matrix3d covariance = centred.transpose() * centred;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues ascending: column 2 is the longest axis (up), column 0 the thinnest
  // (towards the viewer); the width follows, so that the view is a rotation.
  Eigen::Vector3d up = solver.eigenvectors().col(2);
  Eigen::Vector3d front = solver.eigenvectors().col(0);
  const auto skew = [&](const Eigen::Vector3d& axis) {
    return (centred * axis).array().cube().sum();
  };
  // Humanoids have more surface at the feet end (two legs) than at the head end, and
  // their belly in front: the head comes out on top, the belly towards the viewer.
  if (skew(up) > 0) up = -up;
  if (skew(front) < 0) front = -front;
  Eigen::Matrix3d axes;
  axes.row(0) = up.cross(front);
  axes.row(1) = up;
  axes.row(2) = front;
  return axes;
}

}  // namespace

std::vector<ScreenTriangle> ViewMesh(const TriangleMesh& mesh,
                                     const std::vector<Rgb>& colors, const Box& box) {
  if (mesh.num_vertices() == 0) return {};
  const Eigen::RowVector3d centre = mesh.vertices.colwise().mean();
  const Eigen::MatrixX3d centred = mesh.vertices.rowwise() - centre;
  const Eigen::MatrixX3d view = centred * ViewAxes(centred).transpose();
  const Eigen::RowVector3d low = view.colwise().minCoeff();
  const Eigen::RowVector3d high = view.colwise().maxCoeff();
  const double extent_x = std::max(high.x() - low.x(), 1e-12);
  const double extent_y = std::max(high.y() - low.y(), 1e-12);
  const double scale = std::min(box.width / extent_x, box.height / extent_y);
  const double left = box.x + 0.5 * (box.width - scale * extent_x);
  const double top = box.y + 0.5 * (box.height - scale * extent_y);

  std::vector<ScreenTriangle> triangles(mesh.num_faces());
  std::vector<double> depth(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    ScreenTriangle& t = triangles[f];
    Rgb sum;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      t.x[k] = left + scale * (view(v, 0) - low.x());
      t.y[k] = top + scale * (high.y() - view(v, 1));
      sum.r += colors[v].r / 3;
      sum.g += colors[v].g / 3;
      sum.b += colors[v].b / 3;
    }
    const Eigen::RowVector3d a = view.row(mesh.faces(f, 0));
    const Eigen::RowVector3d normal =
        (view.row(mesh.faces(f, 1)) - a).cross(view.row(mesh.faces(f, 2)) - a);
    const double norm = normal.norm();
    // Lit from the viewer; both sides alike, as orientation varies between files.
    const double shade = 0.35 + 0.65 * (norm > 0 ? std::abs(normal.z()) / norm : 0.0);
    t.color = {sum.r * shade, sum.g * shade, sum.b * shade};
    depth[f] = (view(mesh.faces(f, 0), 2) + view(mesh.faces(f, 1), 2) +
                view(mesh.faces(f, 2), 2));
  }
  std::vector<int> order(mesh.num_faces());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return depth[a] < depth[b]; });
  std::vector<ScreenTriangle> sorted;
  sorted.reserve(order.size());
  for (const int f : order) sorted.push_back(triangles[f]);
  return sorted;
}

}  // namespace cmaps::cli
