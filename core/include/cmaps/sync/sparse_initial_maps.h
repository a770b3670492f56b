// Sparse initial maps made first-class (issue 13): users often bring a few keypoint
// matches per pair (a feature matcher, a landmark tool) with many outliers and some
// whole maps mirrored left-right. Snapped to samples, such a map covers a fraction of
// its source's samples; walks of the diffusion (Sec. 3.1) then never reach the other
// rows, and a flipped map poisons the base's soft maps. Before the soft maps, this step
//   1. weighs every correspondence by its agreement with the rest of its map on
//      distances (correspondence_consistency.h: outliers get low weights),
//   2. synchronises the weighted maps over the whole graph (spectral permutation
//      synchronisation, permutation_synchronization.h: flips and the remaining
//      outliers are outvoted by the cycles through other shapes),
//   3. spreads every synchronised map to all source samples from its anchors
//      (anchor_extension.h),
// and hands the resulting complete maps, on the same pairs and with the same weights,
// to the paper's pipeline; in collections of up to complete_graph_max_shapes shapes,
// on every ordered pair (step 2 places every shape's samples in one universe, so it
// reads back the pairs the user did not give too; the built-in matcher's model graph
// is complete up to the same size, initial_maps.h). Maps that already cover their shapes
// (the built-in matcher's, dense user maps) are left alone: in kAuto mode the step runs
// only when the median coverage of the maps is below sparse_coverage.
#ifndef CMAPS_SYNC_SPARSE_INITIAL_MAPS_H_
#define CMAPS_SYNC_SPARSE_INITIAL_MAPS_H_

#include <span>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/anchor_extension.h"
#include "cmaps/sync/permutation_synchronization.h"

namespace cmaps {

enum class SparseMapsMode {
  kAuto,  // run when the median map covers less than sparse_coverage of its source
  kOn,    // always run
  kOff,   // never run (the pipeline before issue 13)
};

struct SparseMapsOptions {
  SparseMapsMode mode = SparseMapsMode::kAuto;
  double sparse_coverage = 0.5;     // in (0, 1]: kAuto's threshold on the median coverage
  bool consistency_weights = true;  // step 1 (off: every correspondence weighs 1)
  int consistency_iterations = 20;  // power iterations of step 1, >= 1
  // Correspondences whose step-1 weight is below this are dropped, in [0, 1).
  double min_weight = 0.0;
  bool synchronize = true;  // step 2 (off: the weighted input maps go to 3)
  // n <= this (and synchronize): every ordered pair read back from step 2, not only
  // the given ones; the added maps weigh the median of the given weights. 0: never.
  // Measured in docs/RESULTS.md ("Sparse keypoint maps", complete graph).
  int complete_graph_max_shapes = 24;
  PermutationSyncOptions sync;
  AnchorExtensionOptions extension;
  absl::Status Validate() const;
};

struct SparseMapsSummary {
  bool applied = false;
  double median_coverage = 0.0;  // mapped rows / source samples, median over maps
  PermutationSyncSummary sync;
  double seconds = 0.0;
  std::string BriefReport() const;
};

// `initial` itself when the step does not apply, else the prepared maps (same pairs,
// same weights, every source sample mapped; up to complete_graph_max_shapes shapes
// also every other pair that step 2 maps). sigma: the collection's (for step 1).
// Fails (InvalidArgument) on bad options or shapes that do not fit the graph, and
// passes on the steps' errors.
absl::StatusOr<ModelGraph> PrepareSparseInitialMaps(const ModelGraph& initial,
                                                    std::span<const Shape> shapes,
                                                    double sigma,
                                                    const SparseMapsOptions& options,
                                                    SparseMapsSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_SYNC_SPARSE_INITIAL_MAPS_H_
