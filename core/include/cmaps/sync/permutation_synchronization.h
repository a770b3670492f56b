// Spectral permutation synchronisation (Pachauri, Kondor and Singh 2013,
// docs/REFERENCES.md) of partial initial maps between samples, the first step of
// sparse_initial_maps.h. Every shape's "active" samples (those a map leaves from or
// arrives at) are the nodes of a symmetric matrix T with 1 on the diagonal and, for
// every correspondence (s -> t) of map i -> j with weight w, w at (i:s, j:t) and
// (j:t, i:s). For cycle-consistent maps over a universe of d points, T = Y Y^T with Y
// the stacked 0/1 assignments of every shape's active samples to the universe, so T's
// d leading eigenvectors U span the same space; outliers and flipped maps are
// perturbations the other maps outvote. Each active sample gets the unit row of U
// (its "universe coordinates") and a map i -> j is read back by matching each active
// sample s of i to the active sample t of j with the largest cosine <U_s, U_t>, kept
// when the choice is mutual (s is also t's best in i) and the cosine reaches
// min_cosine. The output maps are cycle-consistent up to those choices.
//
// Cost: the eigenvectors by Lanczos (Spectra) on an N x N sparse matrix, N = the sum of
// the active samples (2560 for 20 shapes of 128 keypoints), d about the keypoints per
// shape; reading back one map is an |A_i| x d x |A_j| product.
#ifndef CMAPS_SYNC_PERMUTATION_SYNCHRONIZATION_H_
#define CMAPS_SYNC_PERMUTATION_SYNCHRONIZATION_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"

namespace cmaps {

struct PermutationSyncOptions {
  // d; 0: the median number of mapped rows over the maps.
  int universe_size = 0;
  double min_cosine = 0.5;  // in [-1, 1]: a read-back match below this is dropped
  int num_threads = 0;      // OpenMP threads for reading back the maps; 0: default
  absl::Status Validate() const;
};

// One synchronised map: image[s] the sample of the target (kUnmapped when none) and
// confidence[s] its cosine (0 where unmapped).
struct SynchronizedMap {
  int source = 0;
  int target = 0;
  PointMap image;
  std::vector<double> confidence;
};

struct PermutationSyncSummary {
  int active_samples = 0;    // N
  int universe_size = 0;     // d used
  int64_t input_rows = 0;    // mapped rows of the input maps
  int64_t output_rows = 0;   // mapped rows of the synchronised maps
  int64_t changed_rows = 0;  // input rows whose image changed or was dropped
  double seconds = 0.0;
  std::string BriefReport() const;
};

// `weights[m]` (one entry per source sample of graph.maps()[m], or empty for all 1)
// weighs map m's correspondences. Returns one synchronised map per map of `graph`, in
// its order. Fails (InvalidArgument) on bad options or weights that do not fit,
// (FailedPrecondition) when the graph has no correspondence, and (Internal) when the
// eigensolver does not converge.
absl::StatusOr<std::vector<SynchronizedMap>> SynchronizePartialMaps(
    const ModelGraph& graph, const std::vector<int>& samples_per_shape,
    const std::vector<std::vector<double>>& weights,
    const PermutationSyncOptions& options, PermutationSyncSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_SYNC_PERMUTATION_SYNCHRONIZATION_H_
