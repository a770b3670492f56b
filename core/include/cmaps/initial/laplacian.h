// The cotangent Laplace-Beltrami operator of a triangle mesh with a lumped mass matrix,
// on the mesh's main connected component: the per-shape operator from which the
// spectral basis, the descriptors and the functional maps of initial/ are built.
//
// Sign convention: `stiffness` W is symmetric positive semi-definite (the Dirichlet
// energy, f^T W f = integral of |grad f|^2), so the Laplace-Beltrami operator is
// Delta = -M^-1 W, negative semi-definite, and the eigenproblem W phi = lambda M phi
// has lambda >= 0 (lambda = l(l+1) on the unit sphere, once the area is restored).
//
// Invariance: cotangents depend only on edge lengths (intrinsic, unchanged by rigid
// motions) and the mass is divided by the component's total area, so the eigenvalues
// are those of the shape scaled to unit area: independent of the shape's size too.
//
// Orientation: faces of the component are re-oriented consistently (breadth-first over
// manifold edges) and then globally so that the enclosed signed volume is positive
// (outward normals on closed surfaces). A mirrored copy of a shape therefore gets the
// mirror image of the original's outward normals, which is what the orientation term of
// the matcher (Ren et al. 2018) needs to tell the two apart.
#ifndef CMAPS_INITIAL_LAPLACIAN_H_
#define CMAPS_INITIAL_LAPLACIAN_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

struct LaplacianOptions {
  // A face is degenerate (no stiffness, no mass) when its area is below this fraction
  // of its longest edge squared: a repeated vertex, collinear corners.
  double degenerate_relative_area = 1e-10;
  // |cot| of an angle is clamped to this value (about 0.006 degrees): needles and caps
  // of scanned meshes otherwise put entries of 1e8 into W and ruin the factorisation.
  double cot_clamp = 1e4;
  // Vertices whose lumped mass is below this fraction of the mean mass (vertices of
  // degenerate faces only) get this fraction of the mean, so that M is invertible.
  double min_relative_mass = 1e-6;
  absl::Status Validate() const;
};

struct LaplacianSummary {
  int64_t num_vertices = 0;  // of the input mesh
  int64_t num_component_vertices = 0;
  int64_t num_component_faces = 0;
  int64_t num_components = 0;  // connected components (by faces) of the mesh
  int64_t num_degenerate_faces = 0;
  int64_t num_clamped_cotangents = 0;
  int64_t num_mass_floored = 0;
  int64_t num_faces_reoriented = 0;  // flipped to agree with their neighbours
  int64_t num_non_manifold_edges = 0;
  bool globally_flipped = false;  // the whole component was turned inside out
  std::string BriefReport() const;
};

struct CotanLaplacian {
  // Main component: the connected component (through shared vertices of faces) of
  // largest area. Local vertex c is mesh vertex component_vertices[c].
  std::vector<int> component_vertices;    // #Vc mesh vertex ids, increasing
  std::vector<int> vertex_to_component;   // #V: local id, or -1 off the component
  Eigen::MatrixX3i faces;                 // #Fc by 3 local ids, consistently oriented
                                          // (outward), degenerate faces left out
  Eigen::MatrixX3d vertices;              // #Vc by 3, in units of sqrt(area): the
                                          // component translated to its centroid and
                                          // scaled to unit area (rotation untouched)
  Eigen::SparseMatrix<double> stiffness;  // #Vc by #Vc, W above, symmetric PSD
  Eigen::VectorXd mass;                   // #Vc lumped (barycentric) areas, sum 1
  double area = 0.0;                      // component area in the file's units
  LaplacianSummary summary;

  int num_vertices() const { return static_cast<int>(component_vertices.size()); }
};

// Fails (InvalidArgument) when the mesh has a face id out of range or a non-finite
// coordinate, or when the main component has fewer than 4 vertices or zero area.
absl::StatusOr<CotanLaplacian> BuildCotanLaplacian(const TriangleMesh& mesh,
                                                   const LaplacianOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_INITIAL_LAPLACIAN_H_
