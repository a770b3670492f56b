// Dense vertex-to-vertex maps of a built network, for `cmaps export --level vertices`
// and the dense rows of the collection evaluation. The network's consistent maps phi_ij
// (eq 15) live on the M samples; here each is made dense on every vertex of S_i by
// DenseMapFromSampleMap (initial/dense_map.h): a functional map fitted to the sample
// correspondences s -> phi_ij(s) in a small basis (k = 20, where M points determine it
// well), refined by ZoomOut up to k = 100, and every vertex of the source's main
// component takes its nearest target vertex in the spectral embedding.
//
// Vertices the spectral map does not cover (off the main component, unreferenced) take
// the image of their nearest sample, target.samples[phi_ij(vertex_to_sample[v])], the
// sample-level answer; when that sample is unmapped, the dense image of the sample's own
// vertex (on the main component by construction). So every vertex gets an image.
//
// Per-shape data (initial/dense_shape_data.h: the eigenbasis cut to the ZoomOut size,
// the ZoomOut points, local ids) is computed with the matcher's options
// (SpectrumOptions{}, the defaults of BuildOptions::initial.spectrum), so the basis is
// the one the initial maps used. A build computes it for every shape and the snapshot
// keeps it (BuiltCollection::dense_data, section DENS of docs/SNAPSHOT.md), so a dense
// map at query time never solves an eigenproblem; for a snapshot written without it,
// ComputeCollectionDenseData (or AddDenseData) computes it, once per shape involved.
//
// Cost: per shape one eigensolve (100 pairs) at build time, kept as #Vc x 100 floats
// (2 MB at 5k vertices); per pair ZoomOut (16 refits on 1000 points) and a
// nearest-neighbour search of #V_i x #V_j in 100 dimensions (2.5 GMAC at 5k), measured
// in docs/RESULTS.md ("Dense maps").
#ifndef CMAPS_PIPELINE_DENSE_MAPS_H_
#define CMAPS_PIPELINE_DENSE_MAPS_H_

#include <functional>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/initial/dense_map.h"
#include "cmaps/initial/dense_shape_data.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct DenseMapsOptions {
  SpectrumOptions spectrum;  // the matcher's defaults (BuildOptions::initial.spectrum)
  DenseMapOptions dense;     // k = 20 fit, ZoomOut to 100; also the basis size kept
  int num_threads = 2;       // OpenMP threads over shapes (data) and pairs (maps)
  absl::Status Validate() const;
};

// The distinct shapes of `pairs` (both ends), increasing.
std::vector<int> ShapesOfPairs(std::span<const std::pair<int, int>> pairs);

// Dense-map data of collection.shapes[s] for every s in `shapes` (duplicates allowed),
// in parallel over shapes (options.num_threads), stage "spectra" of `progress`, which
// is polled for cancellation between shapes. The basis keeps
// options.dense.zoomout.final_size functions. Fails (InvalidArgument) on an index out
// of range or bad options, Cancelled, or with the first failing shape's error naming it.
absl::StatusOr<CollectionDenseData> ComputeCollectionDenseData(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress);

// For a collection without dense-map data (a snapshot written without it): computes it
// for every shape and sets collection.dense_data; does nothing when it is there. Fails
// as ComputeCollectionDenseData does (and leaves the collection unchanged).
absl::Status AddDenseData(BuiltCollection& collection, const DenseMapsOptions& options,
                          ProgressSink& progress);

// Any sample map made dense: #V_source entries, a target vertex id in [0, #V_target)
// for every source vertex (the rule above for vertices off the main component).
// `sample_map`: M_source entries, target sample indices or kUnmapped (at least 4
// mapped). Fails (InvalidArgument) as DenseMapFromSampleMap does.
absl::StatusOr<std::vector<int>> DenseVertexMap(const Shape& source,
                                                const DenseShapeData& source_data,
                                                const Shape& target,
                                                const DenseShapeData& target_data,
                                                const PointMap& sample_map,
                                                const DenseMapOptions& options = {});

// The former entry points, from full spectra (kept for callers that hold them): each
// converts the spectra with DenseShapeDataFromSpectrum (cut to
// options.zoomout.final_size functions) and gives exactly the map of the data.
struct CollectionSpectra {
  std::vector<std::optional<ShapeSpectrum>> spectra;
  // nullptr when `shape` is out of range or its spectrum was not computed.
  const ShapeSpectrum* Find(int shape) const;
};

// Full spectra of collection.shapes[s] for every s in `shapes`, as
// ComputeCollectionDenseData computes the data (same stage, options and errors).
absl::StatusOr<CollectionSpectra> ComputeCollectionSpectra(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress);

absl::StatusOr<std::vector<int>> DenseVertexMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const PointMap& sample_map,
                                                const DenseMapOptions& options = {});

absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection,
                                                 const CollectionSpectra& spectra, int i,
                                                 int j,
                                                 const DenseMapOptions& options = {});

// phi_ij of collection.maps->network made dense (DenseVertexMap of MapSamples(i, j))
// from the collection's own dense-map data (collection.dense_data, built and kept in
// the snapshot): #V_i entries in [0, #V_j). i == j is the identity (no data needed).
// Fails with FailedPrecondition when the collection has no network or no dense-map
// data for shape i or j (AddDenseData computes it), InvalidArgument on an index out of
// range or data that do not fit the shapes. Thread-safe on a const collection.
absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection, int i,
                                                 int j,
                                                 const DenseMapOptions& options = {});

// The same with the data given apart from the collection (`data`, e.g. computed by
// ComputeCollectionDenseData for a few shapes).
absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection,
                                                 const CollectionDenseData& data, int i,
                                                 int j,
                                                 const DenseMapOptions& options = {});

// The initial map X_ij^init of collection.initial made dense, as DenseNetworkMap does
// for phi_ij (so that initial and consistent maps are compared at the same level).
// Fails with NotFound when M_init has no map i -> j, FailedPrecondition without
// M_init or needed data, InvalidArgument on an index out of range.
absl::StatusOr<std::vector<int>> DenseInitialMap(const BuiltCollection& collection,
                                                 const CollectionDenseData& data, int i,
                                                 int j,
                                                 const DenseMapOptions& options = {});

// Which sample maps ForEachDenseMap makes dense.
enum class DenseMapSource {
  kNetwork,  // phi_ij (DenseNetworkMap)
  kInitial,  // X_ij^init (DenseInitialMap)
};

// DenseNetworkMap of every pair, computed in parallel (options.num_threads) a block of
// a few pairs at a time (memory: a block's maps, not all of them), stage "dense maps"
// of `progress` (polled for cancellation between pairs). `consume(p, map)` is called
// for p = 0, 1, ... in order from the calling thread; an error it returns stops the
// work and is returned. Fails as DenseNetworkMap does (naming the pair) or Cancelled.
absl::Status ForEachDenseNetworkMap(
    const BuiltCollection& collection, const CollectionDenseData& data,
    std::span<const std::pair<int, int>> pairs, const DenseMapsOptions& options,
    ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume);

// As ForEachDenseNetworkMap, for the maps of `source`.
absl::Status ForEachDenseMap(
    const BuiltCollection& collection, const CollectionDenseData& data,
    std::span<const std::pair<int, int>> pairs, DenseMapSource source,
    const DenseMapsOptions& options, ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_DENSE_MAPS_H_
