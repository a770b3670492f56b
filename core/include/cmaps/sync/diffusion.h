// Soft maps from one base shape S_b to every other shape by diffusion-and-sharpening
// over the model graph M_init (Sec. 3.1, eqs 1-2).
//
// Convention (docs/ARCHITECTURE.md): a soft map from S_b to S_i is an M_b x M_i row-major
// sparse matrix; row s is the distribution of base sample s over the samples of S_i, and
// the composition S_b -> S_j -> S_i is C_bj * X_ji.
//
// Walks. W_i^(k) = w_bi^(k) C_bi^(k) (stored unnormalised) sums the contributions of all
// walks of length k from S_b to S_i in M_init:
//   W_i^(0) = I for i = b, 0 otherwise (so W_i^(1) = w_bi^init X_bi^init, the paper's
//             initialisation, for the maps leaving the base),
//   W_i^(k) = sum over maps (j -> i) of P_j^(k-1) * (w_ji^init X_ji^init)      (eq 1)
//   P_j^(k) = w_bj^(k) S(C_bj^(k))  with sharpening during diffusion, else W_j^(k).
// The recursion runs for i = b as well: walks may pass through the base again
// (b -> j -> b -> i), like through any other shape; the paper's eq 1 leaves C_bb
// undefined, and all walks is what the exponential-of-adjacency view of its appendix
// sums. Because X has one 1 per mapped row, X is applied as a column relabelling: the
// product costs O(nonzeros of P), and no dense M x M matrix is ever formed.
//
// Weights. w_bi^(k) = (sum of all entries of W_i^(k)) / M_b, the mean mass per base
// sample, and C_bi^(k) = W_i^(k) / w_bi^(k). With complete initial maps every row of
// W_i^(k) has the same mass, so C^(k) is row-stochastic and w^(k) is the paper's weight
// exactly; with partial maps a row's mass also says how much evidence reached it, rows
// of C^(k) then sum to 1 on average, and w_bi^(1) = coverage(X_bi) * w_bi^init.
// S preserves row sums, and is applied to C = W / w (then multiplied back by w), as
// written in eq 1.
//
// Output (eq 2). A_i = sum_{k=1..k_max} alpha_k P_i^(k), alpha_k = t^k / k!,
// t = t_scale / G (G = ModelGraph::AverageValence). The result is S(A_i) (or A_i without
// sharpening after diffusion); w_bi = its mass / M_b, and soft_maps[i] is it with every
// non-empty row normalised to sum 1 (rows no walk reached stay empty).
//
// k_max. The norm in "||alpha_k S(C^(k))||_1 < 0.01" is taken per base sample:
// alpha_k * (sum of the entries of S(C_bi^(k))) / M_b, i.e. alpha_k times the mean row
// mass of S(C^(k)) (the paper's columns are distributions, so its matrix 1-norm, the
// largest column sum, is alpha_k for stochastic maps; the unnormalised entry sum would
// scale the rule with M). Since C^(k) has mean row mass 1 and S preserves it, the rule
// amounts to alpha_k < kmax_threshold for every reached shape; it is evaluated on the
// matrices anyway (pruning may drop a little mass). k_max is the first k after which the
// criterion holds for every shape reached at step k (the base included, so that a step
// whose walks all end at the base does not stop the diffusion) AND every shape
// reachable from the base (directed) has been reached at some step (otherwise a shape
// at graph distance > k_max would get nothing). The term k = k_max is included in the
// sum. Stops early when no walk of length k exists (M_init has no cycle through the
// reached part), and never after max_steps. Because S preserves row masses, step k_max
// is known before its sharpening: its term enters the sum unsharpened (its share is
// below the threshold, no later step builds on it, and the outer S sharpens it with
// the rest), which saves one of the k_max rounds of sharpening calls.
//
// The three strategies of the paper's Fig. 5:
//   (i)   no sharpening:             sharpen_during = false, sharpen_after = false;
//   (ii)  sharpening after only:     sharpen_during = false, sharpen_after = true;
//   (iii) sharpening throughout:     sharpen_during = true,  sharpen_after = true
//         (the paper's method, the default).
#ifndef CMAPS_SYNC_DIFFUSION_H_
#define CMAPS_SYNC_DIFFUSION_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/sharpening.h"

namespace cmaps {

// SharpeningOptions defaults, except start = kSelfLoop and prune_threshold = 0.01 (see
// DiffusionOptions).
inline SharpeningOptions DefaultDiffusionSharpening() {
  SharpeningOptions options;
  options.start = SharpeningStart::kSelfLoop;
  options.prune_threshold = 0.01;
  return options;
}

struct DiffusionOptions {
  double t_scale = 8.0;          // t = t_scale / G (Sec. 3.1), > 0
  double kmax_threshold = 0.01;  // k_max rule (see above), > 0
  int max_steps = 20;            // hard cap on k_max, >= 1
  bool sharpen_during = true;    // S inside eq 1 and eq 2's sum
  bool sharpen_after = true;     // the outer S of eq 2
  // For every S; its k's build the kNN graphs. Starts the climb next to the input
  // (SharpeningStart::kSelfLoop), not from the even spread (kUniform): measured on an
  // exact map between two 200-point clouds (k = 18), the spread start ends with 75 of
  // 200 rows' argmax wrong and F at 1050 of the input's own 1200, the self-loop start
  // keeps every row and F = 1200; diffusion applies S at every step, so a sharpening
  // that loses good rows would lose them k_max times. Its prune_threshold is 0.01 as
  // the diffusion's own (below).
  SharpeningOptions sharpening = DefaultDiffusionSharpening();
  double sigma = 0.0;  // sharpening kernel width; 0: CollectionSigma(shapes)
  // Sparsity of the walks: after every product, entries below prune_threshold times
  // their row's mass are dropped (a row with mass keeps at least its largest entry),
  // then only the max_row_nonzeros largest are kept (0: no cap), and the row is rescaled
  // to its mass before pruning (so weights are unaffected). 1% of a row is far below what
  // the joint optimisation looks at (its candidates need C > delta = 0.05 of a normalised
  // row, eq 8). Measured on 10 faust5k shapes (M = 256, G = 4, 30% of every initial map
  // wrong in patches, base 0, sharpening throughout): 1e-4 / 64 gave a mean argmax error
  // of 0.162, 45 entries per row and 60 s; 0.01 / 32 gave 0.160, 12.6 entries per row and
  // 20 s. A cap of 8 both sharpens and speeds up further: on 20 faust5k shapes (M = 512,
  // G = 6, 20% wrong in patches, bench/collection_bench with 2 bases) the consistent
  // maps' mean error was 0.0390 with 32 and 0.0375 with 8, and the soft maps took half
  // the time (the sharpening's cost grows with the square of the support per row; the
  // joint optimisation's candidates are the entries above delta = 0.05, at most 20 per
  // row).
  double prune_threshold = 0.01;  // in [0, 1)
  int max_row_nonzeros = 8;       // >= 0
  int num_threads = 0;            // OpenMP threads over target shapes; 0: default
  absl::Status Validate() const;
};

// What happened at step k (one entry per step, k = 1..steps).
struct DiffusionStepStats {
  int k = 0;
  double alpha = 0.0;                        // alpha_k
  int reached_shapes = 0;                    // shapes i != b with a non-empty W_i^(k)
  double mean_row_nonzeros = 0.0;            // of W_i^(k), over its non-empty rows and
                                             // the reached shapes
  double mean_row_nonzeros_sharpened = 0.0;  // of P_i^(k) (= above without sharpening)
  double max_norm = 0.0;                     // max over reached i (base included) of
                                             // alpha_k ||S(C_bi^(k))||_1 / M_b
  double seconds = 0.0;
};

struct DiffusionResult {
  int base = 0;
  std::vector<SoftMap> soft_maps;  // [i]: C_bi, M_b x M_i, rows sum to 1 or are empty;
                                   // 0 x 0 for i == base
  std::vector<double> weights;     // [i]: w_bi (0 for i == base or an unreached shape)
  int steps = 0;                   // k_max
  bool hit_max_steps = false;      // stopped by max_steps, not by the k_max rule
  double t = 0.0;                  // t_scale / G
  double average_valence = 0.0;    // G
  int unreached_shapes = 0;        // shapes i != b that no walk reached (empty C_bi)
  double mean_row_nonzeros = 0.0;  // of the output soft maps, over non-empty rows
  int64_t empty_rows = 0;          // rows of the output maps (i != b) without mass
  std::vector<DiffusionStepStats> step_stats;
  int sharpen_calls = 0;
  int num_threads = 0;  // threads used: options.num_threads, or OpenMP's default for 0
  double seconds = 0.0;

  std::string BriefReport() const;
  std::string FullReport() const;  // BriefReport plus one line per step
};

// Eqs 1-2 from base shape `base`. shapes[i] is shape i of `graph`; with sharpening their
// distance matrices are used. Fails (InvalidArgument) on invalid options, a shape count
// or sample count that does not match the graph, a base out of range, or a graph
// without maps (G = 0); (OutOfRange) if the walk masses overflow a double (weights near
// 1e300); and passes on sharpening's errors.
absl::StatusOr<DiffusionResult> DiffuseFromBase(const ModelGraph& graph,
                                                std::span<const Shape> shapes, int base,
                                                const DiffusionOptions& options);

}  // namespace cmaps

#endif  // CMAPS_SYNC_DIFFUSION_H_
