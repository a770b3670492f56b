// The sharpening operator S of Sec. 3.2 (eqs 3-7): moves the mass of every row of a
// soft map along the target's kNN graph (k = 18, with self loops so mass may stay)
// to maximise the neighbour-preservation objective F (eq 6) over the source's kNN
// graph (k = 6). Solved by the climbing method (Leordeanu and Hebert 2006): a
// multiplicative Baum-Eagon update per simplex that never decreases F.
//
// Conventions (docs/ARCHITECTURE.md): a soft map from S to T is an M_S x M_T row-major
// sparse matrix; row s is the (unnormalised) distribution of s over the samples of T.
// Distances are those of Shape::distances (normalised units); sigma is in the same
// units.
#ifndef CMAPS_SYNC_SHARPENING_H_
#define CMAPS_SYNC_SHARPENING_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/knn_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

// Where the climbing starts inside each scaled simplex {g_s^{t->.} >= 0, sum = C(s,t)}.
// Every flow starts positive either way, so the multiplicative update can reach any t'
// of the 1-ring (a flow at zero stays there).
enum class SharpeningStart {
  // C(s,t) spread evenly over t and its target neighbours (spread, then sharpen).
  kUniform,
  // self_loop_share of C(s,t) stays on t, the rest is spread evenly over its
  // neighbours. With share 0.5 this gave the highest F and the best peaks on every
  // test family of bench/sharpening_bench.cc (point maps with 0-40% errors, sums of
  // point maps, blurred maps). The uniform start blurs sharp inputs (without
  // keep_better_input a correct point map came back with 3.5 non-zeros per row and
  // 2.5% of its peaks moved) and ends at a lower F within 30 iterations; it does
  // better only on random, geometry-free tiny maps (tests/sync/sharpening_test.cc).
  kSelfLoop,
};

struct SharpeningOptions {
  int source_neighbors = 6;          // k of A_S (used by MakeSharpeningContext)
  int target_neighbors = 18;         // k of A_T (used by MakeSharpeningContext)
  int max_iterations = 8;            // climbing steps (see climb_exponent)
  double relative_tolerance = 1e-4;  // stop when F grows by less than this, relatively
  double prune_threshold = 1e-4;     // entries below this fraction of their row's mass
                                     // are dropped from the result (keeps it sparse)
  SharpeningStart start = SharpeningStart::kSelfLoop;  // initial flows, see above
  double self_loop_share = 0.5;  // kSelfLoop only: share of C(s,t) kept on t, in (0, 1)
  // Active set: a flow that falls below this fraction of its simplex's mass C(s,t)
  // during the climb is set to zero (its mass goes to the rest of the simplex), so
  // later iterations only touch the live support. A step with such pruning is kept
  // only if F did not decrease; otherwise it is redone as a plain Baum-Eagon step and
  // pruning is switched off, so the objective trace stays monotone. 0 disables it (the
  // plain, provably monotone climb). Measured on the benchmark's maps, 1e-2 against 0:
  // the same or a higher F, the same peaks, fewer non-zeros, 2.5-5x less time, no
  // rejected step.
  double active_threshold = 1e-2;
  // Accelerated climb: each step uses the gradient raised to this power,
  //   g <- C(s,t) g (dF/dg)^p / sum over the simplex of g (dF/dg)^p,
  // which moves mass towards the best t' as p plain steps would with a fixed gradient.
  // Not covered by the Baum-Eagon guarantee, so a step that lowers F is redone as a
  // plain step and the climb continues plainly (p = 1 is the plain, monotone climb).
  // The kernel is wide (sigma is about two sample spacings at M = 512), so plain steps
  // move mass slowly and 30 of them rarely converge. Measured by
  // bench/sharpening_bench (512 samples, blurred maps and point maps with 20% wrong
  // rows, spheres and FAUST): p = 4 with 8 steps ends within 1% of the F of 30 plain
  // steps (above it on FAUST), with the same share of correct peaks, 2-4x faster, and
  // no step was undone; in the diffusion of 20 faust5k shapes (bench/diffusion_bench,
  // M = 512, 20% wrong) it gave the same argmax error (0.037) in 2.8 s instead of 6.5 s.
  double climb_exponent = 4.0;  // in [1, 16]
  // The input C is itself feasible (every flow on its self loop). When the climb ends
  // below F(C) (a map that is already sharp and consistent), return C unchanged, so
  // that F(S(C)) >= F(C) always holds.
  bool keep_better_input = true;
  int num_threads = 0;  // OpenMP threads; 0 = OpenMP's default
  absl::Status Validate() const;
};

struct SharpeningSummary {
  int iterations = 0;              // Baum-Eagon steps taken
  bool converged = false;          // stopped by relative_tolerance, not max_iterations
  double input_objective = 0.0;    // F(C) of the input map itself
  double initial_objective = 0.0;  // F at the start of the climb (see SharpeningStart)
  double final_objective = 0.0;    // F after climbing, never below initial_objective
  double pruned_objective = 0.0;   // F of the climb's map after the final pruning
  bool returned_input = false;     // keep_better_input applied: the input came back
  std::vector<double> objective_trace;  // F at the start and after every step;
                                        // non-decreasing
  int rejected_prunings = 0;            // climb steps whose active-set pruning was undone
  int rejected_accelerations = 0;       // accelerated steps undone (at most 1)
  double pruned_mass = 0.0;  // total mass dropped by the final pruning (before the
                             // rows were renormalised to their input mass); 0 when
                             // the input came back
  double mean_row_nonzeros_before = 0.0;  // over rows with mass
  double mean_row_nonzeros_after = 0.0;   // over rows with mass
  double seconds = 0.0;

  std::string BriefReport() const;
};

// What sharpening needs of the two shapes: distances and kNN graphs, built once and
// reused for every soft map between the same pair. The graphs are used as given (their
// k, not SharpeningOptions' k, is what counts).
struct SharpeningContext {
  const Shape* source = nullptr;
  const Shape* target = nullptr;
  KnnGraph source_knn;  // k = options.source_neighbors
  KnnGraph target_knn;  // k = options.target_neighbors
  double sigma = 0.0;   // CollectionSigma
};

// Builds the context for soft maps from `source` to `target` (both must outlive it).
// Fails on empty shapes, a distance matrix that does not match the samples, or a sigma
// that is not positive and finite.
absl::StatusOr<SharpeningContext> MakeSharpeningContext(const Shape& source,
                                                        const Shape& target, double sigma,
                                                        const SharpeningOptions& options);

// OK when `soft_map` is M_S x M_T for the context's shapes with finite, non-negative
// entries, the graphs match the shapes and sigma > 0. Sharpen and SharpeningObjective
// check this themselves.
absl::Status ValidateSharpeningInput(const SoftMap& soft_map,
                                     const SharpeningContext& context);

// S(C): same row sums as C, rows re-distributed along target_knn (eq 5). The support
// of S(C)(s, .) lies in the 1-ring ({t} and its target neighbours) of the support of
// C(s, .). Rows without mass stay empty; rows with mass whose source neighbours all
// lack mass do not enter F and are returned as they are (a partial map's lone rows).
// Fails (InvalidArgument) on invalid options or input (see ValidateSharpeningInput);
// `summary`, when given, is then left as a default SharpeningSummary.
// Safe to call concurrently (no shared state); inside an enclosing OpenMP parallel
// region its own loops run on the calling thread. The result does not depend on the
// number of threads.
absl::StatusOr<SoftMap> Sharpen(const SoftMap& soft_map, const SharpeningContext& context,
                                const SharpeningOptions& options,
                                SharpeningSummary* summary = nullptr);

// F(C) of eq 6, evaluated directly over the supports of the rows (used by tests and
// summaries): sum over directed edges (s, s') of source_knn of
// sum_{t, t'} C(s,t) exp(-(d_S(s,s') - d_T(t,t'))^2 / (2 sigma^2)) C(s',t').
// NaN on invalid input (see ValidateSharpeningInput).
double SharpeningObjective(const SoftMap& soft_map, const SharpeningContext& context);

}  // namespace cmaps

#endif  // CMAPS_SYNC_SHARPENING_H_
