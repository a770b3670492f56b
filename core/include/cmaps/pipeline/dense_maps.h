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
// Spectra are computed with the matcher's options (SpectrumOptions{}, the defaults of
// BuildOptions::initial.spectrum), so the basis is the one the initial maps used. The
// snapshot does not hold spectra: they are recomputed, once per shape involved.
//
// Cost: per shape one spectrum (the eigensolve of 100 pairs dominates) held in memory
// (basis #V x 100 doubles plus the matcher's small operators, ~3 MB at 3k vertices);
// per pair ZoomOut (16 refits on 1000 points) and a nearest-neighbour search of
// #V_i x #V_j in 100 dimensions, ~4 GFlop at 3k vertices. Measured (cmaps export
// --level vertices, the 12-shape default collection, 1.5k-5k vertices, 2 cores shared
// with another job): 12 spectra 2.2 s, 132 pairs 27 s, 134 MB peak.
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
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct DenseMapsOptions {
  SpectrumOptions spectrum;  // the matcher's defaults (BuildOptions::initial.spectrum)
  DenseMapOptions dense;     // k = 20 fit, ZoomOut to 100
  int num_threads = 2;       // OpenMP threads over shapes (spectra) and pairs (maps)
  absl::Status Validate() const;
};

// Spectra of some shapes of a collection, one slot per shape (empty when not computed).
struct CollectionSpectra {
  std::vector<std::optional<ShapeSpectrum>> spectra;
  // nullptr when `shape` is out of range or its spectrum was not computed.
  const ShapeSpectrum* Find(int shape) const;
};

// The distinct shapes of `pairs` (both ends), increasing.
std::vector<int> ShapesOfPairs(std::span<const std::pair<int, int>> pairs);

// Spectra of collection.shapes[s] for every s in `shapes` (duplicates allowed), in
// parallel over shapes (options.num_threads), stage "spectra" of `progress`, which is
// polled for cancellation between shapes. Fails (InvalidArgument) on an index out of
// range or bad options, Cancelled, or with the first failing shape's error naming it.
absl::StatusOr<CollectionSpectra> ComputeCollectionSpectra(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress);

// Any sample map made dense: #V_source entries, a target vertex id in [0, #V_target)
// for every source vertex (the rule above for vertices off the main component).
// `sample_map`: M_source entries, target sample indices or kUnmapped (at least 4
// mapped). Fails (InvalidArgument) as DenseMapFromSampleMap does.
absl::StatusOr<std::vector<int>> DenseVertexMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const PointMap& sample_map,
                                                const DenseMapOptions& options = {});

// phi_ij of collection.maps->network made dense (DenseVertexMap of MapSamples(i, j)):
// #V_i entries in [0, #V_j). i == j is the identity (no spectrum needed). Fails with
// FailedPrecondition when the collection has no network or a needed spectrum is
// missing, InvalidArgument on an index out of range.
absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection,
                                                 const CollectionSpectra& spectra, int i,
                                                 int j,
                                                 const DenseMapOptions& options = {});

// The initial map X_ij^init of collection.initial made dense, as DenseNetworkMap does
// for phi_ij (so that initial and consistent maps are compared at the same level).
// Fails with NotFound when M_init has no map i -> j, FailedPrecondition without
// M_init or a needed spectrum, InvalidArgument on an index out of range.
absl::StatusOr<std::vector<int>> DenseInitialMap(const BuiltCollection& collection,
                                                 const CollectionSpectra& spectra, int i,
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
    const BuiltCollection& collection, const CollectionSpectra& spectra,
    std::span<const std::pair<int, int>> pairs, const DenseMapsOptions& options,
    ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume);

// As ForEachDenseNetworkMap, for the maps of `source`.
absl::Status ForEachDenseMap(
    const BuiltCollection& collection, const CollectionSpectra& spectra,
    std::span<const std::pair<int, int>> pairs, DenseMapSource source,
    const DenseMapsOptions& options, ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_DENSE_MAPS_H_
