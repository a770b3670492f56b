// Dense vertex maps from sample maps: a map between the M samples of two shapes (an
// initial map, or a consistent map phi_ij of the network) made dense on all vertices
// of the source's main component, for `cmaps export --level vertices` and attribute
// transfer. A functional map is fitted to the sample correspondences in a small basis
// (where M points determine it well), refined by ZoomOut, and every source vertex takes
// its nearest target vertex in the spectral embedding (functional_map.h).
//
// Computed from the per-shape DenseShapeData (dense_shape_data.h) in single precision
// where the work is (nearest neighbours, the products of the fits), with the fits'
// normal equations in double: the ZoomOut of functional_map.h with the same sizes,
// points and rule, the source points' Gram matrix formed once per map instead of once
// per step. Cost at 5k vertices, K = 100, 1000 points: ZoomOut 16 steps of 1000 x 1000
// nearest neighbours in k = 20..95 dimensions (brute force), then 5k x 5k in 100 (2.5
// GMAC by brute force), which the exact pruned search (nearest_rows.h) cuts to a
// fraction; see docs/RESULTS.md for the measured time.
#ifndef CMAPS_INITIAL_DENSE_MAP_H_
#define CMAPS_INITIAL_DENSE_MAP_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/dense_shape_data.h"
#include "cmaps/initial/functional_map.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/vertex_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct DenseMapOptions {
  int initial_size = 20;      // k of the fit to the sample correspondences (clamped to
                              // half the number of mapped samples)
  ZoomOutOptions zoomout;     // then up to final_size = 100
  int num_threads = 1;        // OpenMP threads of the nearest-neighbour searches (the
                              // result does not depend on it)
  bool pruned_search = true;  // the final search skips points by cluster bounds
                              // (exact: the images of the brute-force search, which
                              // false runs instead, for comparisons)
  absl::Status Validate() const;
};

// `sample_map`: source / target are the indices of `source` / `target`, map has M_S
// target sample indices (kUnmapped allowed; at least 4 mapped). Returns one row per
// vertex of the source's main component (vertices off it have no spectral embedding
// and are left out), with the sample map's source, target and weight.
// Fails (InvalidArgument) on sizes that do not fit the shapes or too few mapped samples.
absl::StatusOr<VertexMap> DenseMapFromSampleMap(const Shape& source,
                                                const DenseShapeData& source_data,
                                                const Shape& target,
                                                const DenseShapeData& target_data,
                                                const InitialMap& sample_map,
                                                const DenseMapOptions& options = {});

// The same from full spectra: DenseShapeDataFromSpectrum of both (cut to
// options.zoomout.final_size functions), so the result is the one of the stored data.
absl::StatusOr<VertexMap> DenseMapFromSampleMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const InitialMap& sample_map,
                                                const DenseMapOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_INITIAL_DENSE_MAP_H_
