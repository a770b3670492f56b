// Per-shape spectral data for the matcher (see shape_spectrum.h).
#include "cmaps/initial/shape_spectrum.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status SpectrumOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(laplacian.Validate());
  CMAPS_RETURN_IF_ERROR(eigen.Validate());
  CMAPS_RETURN_IF_ERROR(wks.Validate());
  if (descriptor_stride < 1) return absl::InvalidArgumentError("descriptor_stride < 1");
  if (operator_size < 2 || operator_size > eigen.num_eigenpairs) {
    return absl::InvalidArgumentError("operator_size must be in [2, num_eigenpairs]");
  }
  if (num_points < 1 || num_points > 1'000'000) {
    return absl::InvalidArgumentError("num_points must be in [1, 1e6]");
  }
  return absl::OkStatus();
}

Eigen::MatrixXd OrientationOperator(const CotanLaplacian& laplacian,
                                    const Eigen::MatrixXd& basis, int k,
                                    const Eigen::VectorXd& function) {
  const Eigen::MatrixX3i& faces = laplacian.faces;
  const Eigen::MatrixX3d& x = laplacian.vertices;
  const Eigen::Index nf = faces.rows();
  Eigen::MatrixXd s(nf, k);         // <n x grad d, grad phi_j> per face
  Eigen::MatrixXd averaged(nf, k);  // area times mean of phi_i over the face
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int v[3] = {faces(f, 0), faces(f, 1), faces(f, 2)};
    const Eigen::Vector3d p[3] = {x.row(v[0]), x.row(v[1]), x.row(v[2])};
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = cross.norm();
    if (!(twice_area > 0)) {
      s.row(f).setZero();
      averaged.row(f).setZero();
      continue;
    }
    const Eigen::Vector3d n = cross / twice_area;
    // Gradient of the hat function of corner i: n x (edge opposite i, counter-
    // clockwise) / (2 A).
    Eigen::Vector3d hat[3];
    for (int i = 0; i < 3; ++i) {
      hat[i] = n.cross(p[(i + 2) % 3] - p[(i + 1) % 3]) / twice_area;
    }
    const Eigen::Vector3d grad_d =
        function[v[0]] * hat[0] + function[v[1]] * hat[1] + function[v[2]] * hat[2];
    const Eigen::Vector3d w = n.cross(grad_d);
    const double c0 = w.dot(hat[0]), c1 = w.dot(hat[1]), c2 = w.dot(hat[2]);
    s.row(f) = c0 * basis.row(v[0]).head(k) + c1 * basis.row(v[1]).head(k) +
               c2 * basis.row(v[2]).head(k);
    averaged.row(f) =
        (0.5 * twice_area / 3.0) *
        (basis.row(v[0]).head(k) + basis.row(v[1]).head(k) + basis.row(v[2]).head(k));
  }
  return averaged.transpose() * s;
}

void SelectZoomOutPoints(const CotanLaplacian& laplacian, int num_mesh_vertices,
                         std::span<const int> samples, int num_points,
                         std::vector<int>* points, std::vector<int>* sample_local) {
  const int nc = laplacian.num_vertices();
  points->clear();
  sample_local->assign(samples.size(), -1);
  if (nc == 0) return;
  std::vector<double> nearest(nc, std::numeric_limits<double>::infinity());
  std::vector<uint8_t> taken(nc, 0);
  auto take = [&](int c) {
    taken[c] = 1;
    points->push_back(c);
    const Eigen::RowVector3d p = laplacian.vertices.row(c);
    for (int u = 0; u < nc; ++u) {
      nearest[u] = std::min(nearest[u], (laplacian.vertices.row(u) - p).squaredNorm());
    }
  };
  // The samples first, then Euclidean farthest points.
  for (size_t i = 0; i < samples.size(); ++i) {
    const int v = samples[i];
    if (v < 0 || v >= num_mesh_vertices) continue;
    const int c = laplacian.vertex_to_component[v];
    (*sample_local)[i] = c;
    if (c >= 0 && !taken[c] && static_cast<int>(points->size()) < num_points) take(c);
  }
  if (points->empty()) take(0);
  const int target_points = std::min(num_points, nc);
  while (static_cast<int>(points->size()) < target_points) {
    int best = -1;
    double best_distance = -1.0;
    for (int u = 0; u < nc; ++u) {
      if (!taken[u] && nearest[u] > best_distance) {
        best = u;
        best_distance = nearest[u];
      }
    }
    if (best < 0) break;
    take(best);
  }
}

absl::StatusOr<ShapeSpectrum> ComputeShapeSpectrum(const TriangleMesh& mesh,
                                                   std::span<const int> samples,
                                                   const SpectrumOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  ShapeSpectrum out;
  CMAPS_ASSIGN_OR_RETURN(out.laplacian, BuildCotanLaplacian(mesh, options.laplacian));
  CMAPS_ASSIGN_OR_RETURN(out.basis, ComputeSpectralBasis(out.laplacian, options.eigen));
  const int nc = out.laplacian.num_vertices();
  const int k = std::min(options.operator_size, out.basis.size());
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd wks,
                         WaveKernelSignature(out.basis, options.wks));
  const int d = static_cast<int>((wks.cols() + options.descriptor_stride - 1) /
                                 options.descriptor_stride);
  out.descriptors.resize(nc, d);
  const Eigen::VectorXd& mass = out.laplacian.mass;
  for (int j = 0; j < d; ++j) {
    Eigen::VectorXd column = wks.col(j * options.descriptor_stride);
    const double norm = std::sqrt(column.dot(mass.cwiseProduct(column)));
    out.descriptors.col(j) = norm > 0 ? Eigen::VectorXd(column / norm) : column;
  }
  const Eigen::MatrixXd phi = out.basis.eigenvectors.leftCols(k);
  const Eigen::MatrixXd mass_phi = mass.asDiagonal() * phi;
  out.descriptor_coefficients = mass_phi.transpose() * out.descriptors;
  out.multiplication_ops.resize(d);
  out.orientation_ops.resize(d);
  for (int j = 0; j < d; ++j) {
    out.multiplication_ops[j] =
        mass_phi.transpose() * (out.descriptors.col(j).asDiagonal() * phi);
    out.orientation_ops[j] = OrientationOperator(out.laplacian, out.basis.eigenvectors, k,
                                                 out.descriptors.col(j));
  }

  SelectZoomOutPoints(out.laplacian, mesh.num_vertices(), samples, options.num_points,
                      &out.points, &out.sample_local);
  return out;
}

}  // namespace cmaps
