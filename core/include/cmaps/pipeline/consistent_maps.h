// The paper's outer loop (Sec. 2.2-2.3): pick base shapes one at a time, compute soft
// maps (Sec. 3) and joint point-to-point maps (Sec. 4) from each, rebuild the
// hub-and-spoke network (Sec. 5) over all bases so far, and stop when its quality
// stabilises.
//
// Base selection (Sec. 2.3):
//   first = argmax_j sum over maps j -> i of w_ji^init        (ties: smaller index)
//   next  = argmin over non-base i of max over bases b of w_bi (the diffusion weights of
//           the most recent soft maps from b)                  (ties: smaller index)
// Stopping rule: after adding a base, the two Table 1 means (neighbour preservation and
// cycle consistency) are compared with the previous network's; when both change by less
// than stop_relative_change times their absolute value, the loop stops. If the new
// network is worse on the sum of the two means, the previous one is kept (the paper:
// "if the quality improves, proceed; otherwise stop and output the most recent set of
// maps" - the most recent set that improved). The other reading, keeping the latest
// network, was measured worse: at 50% wrong ground-truth rows (bench/collection_bench
// --wrong 0.5) it raised the mean error from 0.232 to 0.249 on FAUST-20, 0.146 to 0.181
// on TOSCA cat and 0.158 to 0.177 on TOSCA dog. Also stops at max_bases or when every
// shape is a base.
#ifndef CMAPS_PIPELINE_CONSISTENT_MAPS_H_
#define CMAPS_PIPELINE_CONSISTENT_MAPS_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/network/network.h"
#include "cmaps/network/quality.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/cycle_pruning.h"
#include "cmaps/sync/diffusion.h"
#include "cmaps/sync/joint_optimization.h"
#include "cmaps/sync/sparse_initial_maps.h"

namespace cmaps {

struct ConsistentMapsOptions {
  // Sparse initial maps (a few keypoints per pair) are cleaned and spread to every
  // sample before the soft maps; dense ones pass unchanged (sync/sparse_initial_maps.h).
  SparseMapsOptions sparse;
  // Then maps that the short cycles through them contradict are left out
  // (sync/cycle_pruning.h).
  CyclePruningOptions pruning;
  DiffusionOptions diffusion;
  JointOptimizationOptions joint;
  NetworkOptions network;
  QualityOptions quality;
  // Hard cap on |B|. The 1% rule alone rarely stops early on real collections: on
  // FAUST-20 (M = 512, 20% wrong ground-truth maps, bench/collection_bench) each base
  // still improved both means by 1.6-10%, and 1 / 2 / 4 / 8 bases gave a mean error
  // of 0.0394 / 0.0374 / 0.0359 / 0.0345 in 2.9 / 6.0 / 11.5 / 27.6 s: every doubling
  // buys about 4% at twice the cost. 3 is the median the paper's Table 1 reports for
  // its 20-shape collections (1-4; 3 for SCAPE's 71 shapes), and keeps the build of
  // 20 shapes under 10 s and of 100 under a minute; raise it for large, diverse
  // collections (the paper used 7 and 9 for 86 and 111 man-made shapes).
  int max_bases = 3;
  double stop_relative_change = 0.01;  // Sec. 2.3's 1%
  absl::Status Validate() const;
};

// One iteration of the loop: the base added and the quality of the network after it.
struct BaseIteration {
  int base = 0;
  QualityReport quality;
  DiffusionResult diffusion;  // without its soft maps (dropped after use)
  JointOptimizationSummary joint;
  NetworkSummary network;
};

struct ConsistentMapsSummary {
  SparseMapsSummary sparse;         // the sparse-initial-maps step (applied or not)
  double sparse_seconds = 0.0;      // that step
  CyclePruningSummary pruning;      // and the cycle pruning after it (in sparse_seconds)
  double soft_maps_seconds = 0.0;   // diffusion-and-sharpening, all bases
  double joint_maps_seconds = 0.0;  // joint optimisation, all bases
  double network_seconds = 0.0;     // M_seed, G (eq 14), greedy augmentation
  double index_seconds = 0.0;       // query index of the final network
  std::vector<BaseIteration> iterations;
  int kept_iterations = 0;  // the network returned has this many bases
  std::string stop_reason;
  std::string BriefReport() const;
  // BriefReport, then per base tried (the bases the loop chose, in order; the first
  // kept_iterations are in the network): the base and the reports of its diffusion,
  // joint optimisation, network and quality. For logs (the server logs it per build).
  std::string FullReport() const;
};

struct ConsistentMaps {
  std::vector<int> bases;           // in selection order
  std::vector<BaseMaps> base_maps;  // X_bi, Y_ib of every base
  Network network;
  QualityReport quality;
};

absl::StatusOr<ConsistentMaps> ComputeConsistentMaps(const ModelGraph& initial,
                                                     std::span<const Shape> shapes,
                                                     double sigma,
                                                     const ConsistentMapsOptions& options,
                                                     ProgressSink& progress,
                                                     ConsistentMapsSummary* summary);

// Sec. 2.3's first base: the shape with the largest summed weight of its outgoing
// initial maps.
int FirstBaseShape(const ModelGraph& initial);

// Sec. 2.3's next base, from the diffusion weights w_bi of every base so far
// (weights[k][i] for the k-th base). -1 when every shape is a base.
int NextBaseShape(const std::vector<int>& bases,
                  const std::vector<std::vector<double>>& weights);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_CONSISTENT_MAPS_H_
