// Everything the functional-map matcher needs about one shape, computed once per shape
// and never per pair (papers: docs/REFERENCES.md):
// Laplacian and eigenbasis, WKS descriptors, their reduced multiplication operators
// (descriptor commutativity, Nogneng & Ovsjanikov 2017) and orientation operators (Ren
// et al. 2018), and the points on which ZoomOut runs.
//
// Orientation operator of a descriptor d (Ren et al. 2018, BCICP, Sec. 4): the linear
// map g -> <n x grad d, grad g>, with n the outward face normal (laplacian.h). For an
// orientation-preserving isometry it commutes with the map's pull-back; for an
// orientation-reversing one (a left-right flip) it anti-commutes, because the
// rotation by 90 degrees in the tangent plane, n x ., changes sign under reflections.
// Reduced: O_ij = integral phi_i <n x grad d, grad phi_j>, gradients per face (P1).
#ifndef CMAPS_INITIAL_SHAPE_SPECTRUM_H_
#define CMAPS_INITIAL_SHAPE_SPECTRUM_H_

#include <Eigen/Core>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/descriptors.h"
#include "cmaps/initial/laplacian.h"
#include "cmaps/initial/spectral_basis.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct SpectrumOptions {
  LaplacianOptions laplacian;
  EigenOptions eigen;         // K = 100 eigenpairs: the final size of ZoomOut
  WksOptions wks;             // 100 energies
  int descriptor_stride = 5;  // every 5th WKS energy enters the matcher: 20 descriptors
  int operator_size = 40;     // k of the reduced descriptor / orientation operators,
                              // the largest basis the initial map may use
  int num_points = 1000;      // ZoomOut points: the shape's samples, then Euclidean
                              // farthest points (rigid-motion invariant) up to this many
  absl::Status Validate() const;
};

struct ShapeSpectrum {
  CotanLaplacian laplacian;
  SpectralBasis basis;
  Eigen::MatrixXd descriptors;              // #Vc by D, WKS columns scaled to unit M-norm
  Eigen::MatrixXd descriptor_coefficients;  // operator_size by D: Phi^T M d
  std::vector<Eigen::MatrixXd> multiplication_ops;  // D of k x k: Phi^T M diag(d) Phi
  std::vector<Eigen::MatrixXd> orientation_ops;     // D of k x k: see above
  std::vector<int> points;        // ZoomOut points, local (component) vertex ids
  std::vector<int> sample_local;  // per shape sample: local vertex id or -1

  int operator_size() const { return static_cast<int>(descriptor_coefficients.rows()); }
};

// `samples`: mesh vertex ids (a Shape's samples; may be empty). Fails when the
// Laplacian or the eigensolver fails (see there) or the options are invalid.
absl::StatusOr<ShapeSpectrum> ComputeShapeSpectrum(const TriangleMesh& mesh,
                                                   std::span<const int> samples,
                                                   const SpectrumOptions& options = {});
inline absl::StatusOr<ShapeSpectrum> ComputeShapeSpectrum(
    const Shape& shape, const SpectrumOptions& options = {}) {
  return ComputeShapeSpectrum(shape.mesh, shape.samples, options);
}

// The ZoomOut points of ShapeSpectrum::points (the local ids of the samples on the main
// component, then Euclidean farthest points of the component, up to num_points in all)
// and the samples' local ids (-1 off the component or out of range); also used by
// dense_shape_data.h, so both compute the same points.
void SelectZoomOutPoints(const CotanLaplacian& laplacian, int num_mesh_vertices,
                         std::span<const int> samples, int num_points,
                         std::vector<int>* points, std::vector<int>* sample_local);

// The reduced orientation operator of `function` (#Vc values) in the first k basis
// functions; exposed for tests.
Eigen::MatrixXd OrientationOperator(const CotanLaplacian& laplacian,
                                    const Eigen::MatrixXd& basis, int k,
                                    const Eigen::VectorXd& function);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_SHAPE_SPECTRUM_H_
