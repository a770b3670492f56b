// Initial maps that the cycles through them contradict, left out of M_init before the
// soft maps. A flipped map of a symmetric body is as isometric as the right one, so its
// weight cannot see it, but the 2- and 3-cycles through it do (maps/map_cycle_scores.h:
// the median return distance of those cycles). The diffusion of Sec. 3.1 otherwise
// carries a flipped map straight into the base's soft map of its target, and X_bj o
// Y_ib is flipped for every pair with that shape.
//
// A map is left out when its score is above both min_score_sigma sigmas and
// relative_score times the median score of all maps (so that a collection whose maps
// are all noisy keeps them: only maps much worse than the typical one go), worst first,
// and only when no shape loses a directed path to another (the diffusion walks from
// each base along the maps).
//
// Only sparse model graphs are pruned (not every ordered pair mapped, e.g. the
// matcher's kNN + spanning-tree graph above 24 shapes): in a complete graph every
// shape has a direct map from the base, and the network's cycle test outvotes the
// flips. Measured (docs/RESULTS.md, "Cycle pruning"): FAUST-100 from the meshes alone
// 0.1338 -> 0.0532, while on the complete FAUST-20 graph pruning cost 3% (0.0314 ->
// 0.0322-0.0327 for bounds of 1-2 sigma: another first base, one base kept).
#ifndef CMAPS_SYNC_CYCLE_PRUNING_H_
#define CMAPS_SYNC_CYCLE_PRUNING_H_

#include <span>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct CyclePruningOptions {
  bool enabled = true;
  bool sparse_graphs_only = true;  // leave complete model graphs as they are
  double min_score_sigma = 1.0;    // in units of the collection's sigma
  double relative_score = 3.0;     // times the median score
  absl::Status Validate() const;
};

struct CyclePruningSummary {
  int maps = 0;
  int candidates = 0;         // above both bounds
  int left_out = 0;           // candidates removed (the others keep paths that need them)
  double median_score = 0.0;  // units of sigma
  std::string BriefReport() const;
};

// `graph` without the maps left out (the others in their order). Fails on bad options.
absl::StatusOr<ModelGraph> PruneInconsistentMaps(const ModelGraph& graph,
                                                 std::span<const Shape> shapes,
                                                 double sigma,
                                                 const CyclePruningOptions& options,
                                                 CyclePruningSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_SYNC_CYCLE_PRUNING_H_
