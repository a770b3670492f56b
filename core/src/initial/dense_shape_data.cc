// Per-shape data of dense vertex maps (see dense_shape_data.h).
#include "cmaps/initial/dense_shape_data.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status DenseShapeData::Validate(int num_mesh_vertices, int num_samples) const {
  const int nc = num_vertices();
  if (nc < 4 || size() < 2) {
    return absl::InvalidArgumentError("fewer than 4 vertices or 2 basis functions");
  }
  if (!basis.allFinite()) return absl::InvalidArgumentError("non-finite basis value");
  if (static_cast<int>(component_vertices.size()) != nc) {
    return absl::InvalidArgumentError("component vertices do not fit the basis");
  }
  for (int c = 0; c < nc; ++c) {
    const int v = component_vertices[c];
    if (v < 0 || v >= num_mesh_vertices || (c > 0 && v <= component_vertices[c - 1])) {
      return absl::InvalidArgumentError(
          absl::StrCat("component vertex ", c, " out of range or out of order"));
    }
  }
  if (points.empty() || static_cast<int>(points.size()) > nc) {
    return absl::InvalidArgumentError("no ZoomOut points, or more than vertices");
  }
  std::vector<char> seen(nc, 0);
  for (const int c : points) {
    if (c < 0 || c >= nc || seen[c]) {
      return absl::InvalidArgumentError("ZoomOut point out of range or repeated");
    }
    seen[c] = 1;
  }
  if (static_cast<int>(sample_local.size()) != num_samples) {
    return absl::InvalidArgumentError("local sample ids do not fit the samples");
  }
  for (const int c : sample_local) {
    if (c < -1 || c >= nc)
      return absl::InvalidArgumentError("local sample id out of range");
  }
  return absl::OkStatus();
}

const DenseShapeData* CollectionDenseData::Find(int shape) const {
  if (shape < 0 || shape >= static_cast<int>(shapes.size()) || !shapes[shape]) {
    return nullptr;
  }
  return &*shapes[shape];
}

DenseShapeData DenseShapeDataFromSpectrum(const ShapeSpectrum& spectrum, int max_size) {
  DenseShapeData out;
  const int k = std::max(0, std::min(max_size, spectrum.basis.size()));
  out.basis = spectrum.basis.eigenvectors.leftCols(k).cast<float>();
  out.component_vertices = spectrum.laplacian.component_vertices;
  out.points = spectrum.points;
  out.sample_local = spectrum.sample_local;
  return out;
}

absl::StatusOr<DenseShapeData> ComputeDenseShapeData(const Shape& shape,
                                                     const SpectrumOptions& options,
                                                     int max_size) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  ShapeSpectrum spectrum;
  CMAPS_ASSIGN_OR_RETURN(spectrum.laplacian,
                         BuildCotanLaplacian(shape.mesh, options.laplacian));
  CMAPS_ASSIGN_OR_RETURN(spectrum.basis,
                         ComputeSpectralBasis(spectrum.laplacian, options.eigen));
  SelectZoomOutPoints(spectrum.laplacian, shape.mesh.num_vertices(), shape.samples,
                      options.num_points, &spectrum.points, &spectrum.sample_local);
  return DenseShapeDataFromSpectrum(spectrum, max_size);
}

}  // namespace cmaps
