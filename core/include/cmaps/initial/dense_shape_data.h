// What a dense vertex map (dense_map.h) needs of one shape, and nothing more: computed
// once per shape (at build time, pipeline/dense_maps.h) and kept in the snapshot
// (pipeline/dense_data_codec.h), so that a dense map at query time costs only its
// ZoomOut and its nearest-neighbour search, never an eigensolve.
//
// Of the matcher's ShapeSpectrum (shape_spectrum.h) a dense map uses the eigenbasis
// (ZoomOut fits and the nearest neighbours in the spectral embedding), the ZoomOut
// points, the samples' local ids and the local-to-mesh vertex ids; not the eigenvalues,
// the mass, the descriptors or their operators (the fits are plain least squares on
// points). The basis is kept in single precision: the dense map computes its
// nearest neighbours in float anyway (a float basis changes no image; see the tests of
// initial/dense_map), and it halves the snapshot: at 5k vertices and K = 100, 2.0 MB
// per shape (#Vc x K x 4 bytes plus 4 bytes per vertex, point and sample).
#ifndef CMAPS_INITIAL_DENSE_SHAPE_DATA_H_
#define CMAPS_INITIAL_DENSE_SHAPE_DATA_H_

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct DenseShapeData {
  // #Vc by K: the first K Laplace-Beltrami eigenfunctions of the main component,
  // M-orthonormal (unit-area units), column 0 constant; rounded to float.
  Eigen::MatrixXf basis;
  std::vector<int> component_vertices;  // #Vc: local vertex c is mesh vertex [c]
  std::vector<int> points;              // ZoomOut points, distinct local ids
  std::vector<int> sample_local;        // per sample of the shape: local id or -1

  int num_vertices() const { return static_cast<int>(basis.rows()); }
  int size() const { return static_cast<int>(basis.cols()); }
  // OK when the data fits a shape of `num_mesh_vertices` vertices and `num_samples`
  // samples: at least 4 local vertices and 2 basis functions, finite basis values,
  // increasing component vertices in range, points and local sample ids in range,
  // at least one point. InvalidArgument naming the first violation otherwise.
  absl::Status Validate(int num_mesh_vertices, int num_samples) const;
};

// The data of some shapes of a collection, one slot per shape (empty: not computed).
// A built collection holds it for every shape (pipeline/build_pipeline.h).
struct CollectionDenseData {
  std::vector<std::optional<DenseShapeData>> shapes;
  // nullptr when `shape` is out of range or its data was not computed.
  const DenseShapeData* Find(int shape) const;
};

// The data of `spectrum`, its basis cut to the first min(max_size, K) functions.
DenseShapeData DenseShapeDataFromSpectrum(const ShapeSpectrum& spectrum, int max_size);

// The same without the matcher's descriptors and operators (Laplacian, eigenbasis and
// ZoomOut points only; identical values, as the same code computes them). Fails as
// ComputeShapeSpectrum does.
absl::StatusOr<DenseShapeData> ComputeDenseShapeData(const Shape& shape,
                                                     const SpectrumOptions& options,
                                                     int max_size);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_DENSE_SHAPE_DATA_H_
