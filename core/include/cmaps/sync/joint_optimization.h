// Joint point-to-point map optimisation (Sec. 4, eqs 8-13): from the soft maps C_bi of
// a base shape S_b, extract maps X_bi: S_b -> S_i and their approximate inverses
// Y_ib: S_i -> S_b for every other shape, all at once, maximising
//
//   F = F_align (eq 10) + lambda F_nb (eq 11) + mu F_reg (eq 12)          (eq 13)
//
// with every row of X_bi and Y_ib picking one label among its candidates (eqs 8-9).
//
// Terms, with r = alignment_radius_sigmas * sigma and [.] the 0/1 indicator:
//   align_1(X_bi) = sum_s w_bi [d_i(X_bi(s), X_bi^init(s)) <= r]      for (b,i) in M_init
//   align_1(Y_ib) = sum_t w_ib [d_b(Y_ib(t), X_ib^init(t)) <= r]      for (i,b) in M_init
//   align_2(X_bi, Y_jb) = sum_s sum_{t': Y_jb(t') = s}
//                         w_ij [d_j(t', X_ij^init(X_bi(s))) <= r]     for (i,j), i,j != b
//   F_nb  = sum_i sum_{(s,s') in A_b} [|d_b(s,s') - d_i(X_bi(s), X_bi(s'))| <= r]
//   F_reg = sum_i sum_s [d_b(Y_ib(X_bi(s)), s) <= r]         (align_2 with the identity)
// An unmapped initial image scores 0. A_b is the directed kNN graph of the base
// (k = neighbors, E_b = M_b k edges); the weight of the identity is 1.
//
// Normalisation. As in the paper, F_align is divided by M (we use M_b for the sums over
// base samples, M_i for align_1(Y_ib); identical when all shapes have M samples) and F_nb
// by E_b. The paper leaves F_reg unnormalised; we divide it by M_b as well (option
// normalize_regularization), so that every term is a mean over points and lambda, mu
// are relative weights whose meaning does not change with M. Measured on synthetic
// collections with ground truth (bench/joint_optimization_bench.cc,
// BM_RegularizationScaling, 8 shapes, 3 seeds): normalised, F_reg is 87% of F at
// M = 128 and at M = 512; unnormalised it is 99.89% and 99.97%, the alignment share
// falling from 3.5e-4 to 0.9e-4 as M grows, i.e. the data term only breaks ties. The
// fraction of points mapped within 2 sigma of the truth is the same at M = 128 (X 99.3%,
// Y 97.6% vs 97.4%) and better normalised at M = 512 (Y 99.58% vs 98.91%, X 99.96% vs
// 99.93%).
//
// Candidates (eq 8). Row s of X_bi may take t only if C_bi(s,t) > delta; row t of Y_ib
// may take s only if C_bi(s,t) > delta (the column of C). At most max_candidates are
// kept per row (the largest entries). Feasibility fallbacks, counted in the summary:
//   - a row with entries but none above delta keeps its `fallback_candidates` largest;
//   - a row (or column) with no entry at all borrows the candidates of the nearest sample
//     of the same shape (by its distance matrix) that has some.
//
// Solver. The relaxation (each row a distribution on its candidates) is a polynomial of
// degree 2 with non-negative coefficients, maximised by the climbing method: the
// Baum-Eagon growth transform x_a <- x_a dF/dx_a / sum_b x_b dF/dx_b on every simplex at
// once, which never decreases F (Baum and Sell 1968). It starts from C restricted to the
// candidates and renormalised (rows of C for X, columns for Y). Each row is then rounded
// to its argmax and improved by sweeps of greedy coordinate ascent (ICM) on the exact
// discrete objective, which is monotone as well.
#ifndef CMAPS_SYNC_JOINT_OPTIMIZATION_H_
#define CMAPS_SYNC_JOINT_OPTIMIZATION_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct JointOptimizationOptions {
  double lambda = 10.0;                  // weight of F_nb in eq 13
  double mu = 100.0;                     // weight of F_reg in eq 13
  double delta = 0.05;                   // candidate threshold on C (eq 8), in [0, 1)
  double alignment_radius_sigmas = 2.0;  // r = this * sigma, for alpha, W^nb, identity
  int neighbors = 6;                     // k of the base's kNN graph A_b (eq 11)
  // Climbing iterations on the relaxation. The rounding and ICM that follow do most of
  // the work: on FAUST-20 (bench/collection_bench, 4 bases) 15 iterations instead of
  // 50 changed the final mean error from 0.0359 to 0.0362 and cut this stage from
  // 1.65 s to 0.63 s.
  int max_iterations = 20;
  double relative_tolerance = 1e-5;      // stop climbing when F grows by less than this
                                         // fraction of itself in one iteration
  int fallback_candidates = 3;           // kept for a row with no entry above delta
  int max_candidates = 32;               // per row (largest C kept); 1/delta rows of a
                                         // normalised C never reach it, hub columns may
  int max_icm_sweeps = 10;               // greedy sweeps after rounding; 0 disables
  bool normalize_regularization = true;  // F_reg / M_b (see above); false: paper's eq 12
  absl::Status Validate() const;
};

// The terms of eq 13, each already normalised as described above, before weighting.
struct JointObjectiveTerms {
  double align_forward = 0.0;   // sum over (b,i) in M_init of align_1(X_bi) / M_b
  double align_backward = 0.0;  // sum over (i,b) in M_init of align_1(Y_ib) / M_i
  double align_pairs = 0.0;     // sum over (i,j), i,j != b, of align_2(X_bi,Y_jb) / M_b
  double neighbors = 0.0;       // F_nb (eq 11)
  double regularization = 0.0;  // F_reg (eq 12), / M_b when normalize_regularization
  double total = 0.0;           // align_* + lambda neighbors + mu regularization

  double align() const { return align_forward + align_backward + align_pairs; }
};

struct JointOptimizationSummary {
  int num_shapes = 0;
  int num_rows = 0;        // rows of all X_bi and Y_ib (one label each)
  int num_candidates = 0;  // summed over rows
  // Feasibility fallbacks (see above), X rows (base samples) and Y rows separately.
  int x_rows_soft_fallback = 0;      // entries of C, none above delta
  int x_rows_neighbor_fallback = 0;  // empty row of C
  int y_rows_soft_fallback = 0;      // entries in the column of C, none above delta
  int y_rows_neighbor_fallback = 0;  // empty column of C
  int rows_capped = 0;               // rows cut to max_candidates
  int x_rows_without_candidates() const {
    return x_rows_soft_fallback + x_rows_neighbor_fallback;
  }
  int y_rows_without_candidates() const {
    return y_rows_soft_fallback + y_rows_neighbor_fallback;
  }

  // Climbing on the relaxation: objective_trace[k] = F(x_k), k = 0..iterations,
  // non-decreasing.
  int iterations = 0;
  std::vector<double> objective_trace;
  double relaxed_initial = 0.0;
  double relaxed_final = 0.0;
  // Discrete objective after argmax rounding, and after the ICM sweeps.
  JointObjectiveTerms rounded;
  JointObjectiveTerms final_terms;
  int icm_sweeps = 0;
  int icm_changes = 0;  // label changes made by ICM
  double setup_seconds = 0.0;
  double climbing_seconds = 0.0;
  double icm_seconds = 0.0;

  std::string BriefReport() const;
};

// The maps of one base shape. x[i] has M_b entries (images in S_i), y[i] has M_i
// entries (images in S_b); both are empty for i == base.
struct BaseMaps {
  int base = 0;
  std::vector<PointMap> x;  // X_bi: base samples -> samples of shape i
  std::vector<PointMap> y;  // Y_ib: samples of shape i -> base samples
};

// Solves eq 13 for base shape `base`.
//   initial:   M_init over shapes.size() shapes (its maps give alpha, eq 10).
//   shapes:    distances (M_i x M_i) are all that is used.
//   soft_maps: C_bi (M_b x M_i, non-negative) for every i != base; soft_maps[base] is
//              ignored. A C_bi without any entry fails (FailedPrecondition).
//   sigma:     CollectionSigma(shapes) (> 0), in the units of Shape::distances.
// Every row of the result is mapped (never kUnmapped). InvalidArgument on inputs whose
// sizes or values do not fit.
absl::StatusOr<BaseMaps> OptimizeJointMaps(const ModelGraph& initial,
                                           std::span<const Shape> shapes, int base,
                                           const std::vector<SoftMap>& soft_maps,
                                           double sigma,
                                           const JointOptimizationOptions& options,
                                           JointOptimizationSummary* summary = nullptr);

// Eq 13 evaluated for given maps (kUnmapped entries contribute nothing), with the same
// normalisation and weights as OptimizeJointMaps. maps.x / maps.y must have one entry
// per shape, sized as above (entries for the base ignored).
absl::StatusOr<JointObjectiveTerms> EvaluateJointObjective(
    const ModelGraph& initial, std::span<const Shape> shapes, const BaseMaps& maps,
    double sigma, const JointOptimizationOptions& options);

}  // namespace cmaps

#endif  // CMAPS_SYNC_JOINT_OPTIMIZATION_H_
