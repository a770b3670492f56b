// The objective of eq 13 over candidate labels, for the joint optimisation of Sec. 4:
// the layout of the variables (one row per point of every X_bi and Y_ib, one slot per
// candidate label of a row), the unary alignment terms, and dF/dx computed through
// inverse candidate lists, so that no pair list and no dense M x M matrix is stored
// (the 0/1 factors of the potential pairs are kept as bits).
//
// F(x) = sum_a u_a x_a + sum_{pairs (a,b)} q_ab x_a x_b with u, q >= 0 and no pair
// inside one row; x is a distribution over the slots of each row (the relaxation) or
// one-hot per row (the discrete problem). Both are evaluated by the same code.
#ifndef CMAPS_SYNC_INTERNAL_JOINT_PROBLEM_H_
#define CMAPS_SYNC_INTERNAL_JOINT_PROBLEM_H_

#include <cstdint>
#include <span>
#include <vector>

#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/joint_optimization.h"
#include "sync/internal/joint_candidates.h"

namespace cmaps::sync_internal {

struct JointProblemSetup {
  const ModelGraph* initial = nullptr;
  std::span<const Shape> shapes;
  int base = 0;
  double radius = 0.0;  // r = alignment_radius_sigmas * sigma
  double lambda = 0.0;
  double mu = 0.0;
  int neighbors = 6;
  bool normalize_regularization = true;
};

// Below this many slots the work is too small for OpenMP to pay off.
inline constexpr int kJointParallelSlots = 1 << 14;

enum class RowKind : uint8_t { kX, kY };

// Contributions of the quadratic terms to dF/dx_a, unweighted (before lambda, mu).
struct SlotTerms {
  double align_pairs = 0.0;
  double neighbors = 0.0;
  double regularization = 0.0;
};

class JointProblem {
 public:
  // x_candidates[i] has M_b rows with labels in S_i, y_candidates[i] has M_i rows with
  // labels in S_b; entries for i == base are ignored. The caller has validated sizes
  // and label ranges; `setup` and everything it points to must outlive the problem.
  JointProblem(const JointProblemSetup& setup,
               const std::vector<JointCandidates>& x_candidates,
               const std::vector<JointCandidates>& y_candidates);

  int num_rows() const { return static_cast<int>(row_kind_.size()); }
  int num_slots() const { return static_cast<int>(label_.size()); }
  int row_begin(int row) const { return row_offsets_[row]; }
  int row_end(int row) const { return row_offsets_[row + 1]; }
  RowKind row_kind(int row) const { return row_kind_[row]; }
  int row_shape(int row) const { return others_[row_other_[row]].shape; }  // i
  int row_point(int row) const { return row_point_[row]; }  // s (X) or t (Y)
  int slot_row(int slot) const { return slot_row_[slot]; }
  int label(int slot) const { return label_[slot]; }     // t (X) or s (Y)
  double unary(int slot) const { return unary_[slot]; }  // align_1 of the slot
  // Row ids of X_bi(s, .) and Y_ib(t, .); i != base.
  int x_row(int shape, int s) const { return others_[other_of_[shape]].x_row0 + s; }
  int y_row(int shape, int t) const { return others_[other_of_[shape]].y_row0 + t; }
  const std::vector<double>& initial_values() const { return initial_; }
  double lambda() const { return lambda_; }
  double mu() const { return mu_; }

  SlotTerms Terms(int slot, std::span<const double> x) const;
  // dF/dx_a for one slot, and for all of them (OpenMP over slots).
  double Gradient(int slot, std::span<const double> x) const;
  void Gradient(std::span<const double> x, std::span<double> gradient) const;
  // gradient[b] += scale * d^2F / dx_slot dx_b for every partner b of `slot`: keeps a
  // gradient exact when x_slot changes by `scale` (F is quadratic, no pair in a row).
  void AddPartners(int slot, double scale, std::span<double> gradient) const;
  // F(x) from the gradient at x: F = (1/2) sum_a x_a (dF/dx_a + u_a), exact for a
  // polynomial of degree 2.
  double ObjectiveFromGradient(std::span<const double> x,
                               std::span<const double> gradient) const;
  // Every term of eq 13 at x.
  JointObjectiveTerms Evaluate(std::span<const double> x) const;

 private:
  struct PairMap {
    int other = 0;      // index into others_ of the shape at the far end
    double coef = 0.0;  // w / M_b
    const PointMap* map = nullptr;
  };
  struct Other {  // one non-base shape i
    int shape = 0;
    int size = 0;                                 // M_i
    const float* dist = nullptr;                  // M_i x M_i, column-major
    int x_row0 = 0;                               // rows of X_bi: x_row0 + s
    int y_row0 = 0;                               // rows of Y_ib: y_row0 + t
    std::vector<int> inv_x_offsets, inv_x_slots;  // per t of S_i: slots of X_bi = t
    std::vector<int> inv_y_offsets, inv_y_slots;  // per s of S_b: slots of Y_ib = s
    std::vector<PairMap> out_pairs;  // maps i -> j, j != b: align_2(X_bi, Y_jb)
    std::vector<PairMap> in_pairs;   // maps j -> i, j != b: align_2(X_bj, Y_ib)
  };

  enum class Term { kAlignPairs = 0, kNeighbors = 1, kRegularization = 2 };
  template <typename Near, typename Visit>
  void ForEachPartner(int slot, Near&& near, Visit&& visit) const;
  template <typename Visit>
  void ForEachRecordedPartner(int slot, Visit&& visit) const;
  void RecordPairs();  // fills bits_ from the distance matrices, once

  double BaseDistance(int s, int q) const { return base_dist_[s + q * base_size_]; }
  static double Distance(const Other& o, int a, int b) { return o.dist[a + b * o.size]; }

  double radius_ = 0.0;
  double lambda_ = 0.0;
  double mu_ = 0.0;
  double nb_coef_ = 0.0;   // 1 / E_b
  double reg_coef_ = 0.0;  // 1 / M_b, or 1
  int base_size_ = 0;
  const float* base_dist_ = nullptr;
  std::vector<int> adj_offsets_, adj_points_;  // A_b both ways, with multiplicity
  std::vector<float> adj_dist_;                // d_b along those edges

  std::vector<Other> others_;
  std::vector<int> other_of_;  // shape -> index into others_ (-1 for the base)
  std::vector<int> row_offsets_;
  std::vector<RowKind> row_kind_;
  std::vector<int> row_other_, row_point_;
  std::vector<int> slot_row_, label_;
  std::vector<double> unary_, initial_;
  // The 0/1 factor of every potential pair, in the order TermsImpl visits them: one
  // bit each, slot a's bits from word word_offsets_[a]. About 1.5 MB for 20 shapes of
  // 512 samples; it spares the per-iteration random reads of M x M distances.
  std::vector<int64_t> word_offsets_;
  std::vector<uint64_t> bits_;
};

}  // namespace cmaps::sync_internal

#endif  // CMAPS_SYNC_INTERNAL_JOINT_PROBLEM_H_
