// The sharpening operator S of Sec. 3.2 (eqs 3-7): moves the mass of every row of a
// soft map along the target's kNN graph (k = 18, with self loops so mass may stay)
// to maximise the neighbour-preservation objective F (eq 6) over the source's kNN
// graph (k = 6). Solved by the climbing method (Leordeanu and Hebert 2006): a
// multiplicative Baum-Eagon update per simplex that never decreases F.
#ifndef CMAPS_SYNC_SHARPENING_H_
#define CMAPS_SYNC_SHARPENING_H_

#include "absl/status/status.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/knn_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct SharpeningOptions {
  int source_neighbors = 6;    // k of A_S
  int target_neighbors = 18;   // k of A_T
  int max_iterations = 30;     // climbing iterations
  double relative_tolerance = 1e-4;  // stop when F grows by less than this, relatively
  double prune_threshold = 1e-4;     // entries below this fraction of their row's mass
                                     // are dropped from the result (keeps it sparse)
  absl::Status Validate() const;
};

struct SharpeningSummary {
  int iterations = 0;
  double initial_objective = 0.0;  // F before climbing
  double final_objective = 0.0;    // F after climbing, never below initial_objective
  double mean_row_nonzeros_before = 0.0;
  double mean_row_nonzeros_after = 0.0;
};

// What sharpening needs of the two shapes: distances and kNN graphs, built once and
// reused for every soft map between the same pair.
struct SharpeningContext {
  const Shape* source = nullptr;
  const Shape* target = nullptr;
  KnnGraph source_knn;  // k = options.source_neighbors
  KnnGraph target_knn;  // k = options.target_neighbors
  double sigma = 0.0;   // CollectionSigma
};

// S(C): same row sums as C, rows re-distributed along target_knn (eq 5).
SoftMap Sharpen(const SoftMap& soft_map, const SharpeningContext& context,
                const SharpeningOptions& options, SharpeningSummary* summary = nullptr);

// F(C) of eq 6, evaluated directly (used by tests and summaries).
double SharpeningObjective(const SoftMap& soft_map, const SharpeningContext& context);

}  // namespace cmaps

#endif  // CMAPS_SYNC_SHARPENING_H_
