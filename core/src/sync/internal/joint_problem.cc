// The objective of eq 13 over candidate labels and its gradient (see joint_problem.h).
#include "sync/internal/joint_problem.h"

#include <algorithm>
#include <cmath>

#include "cmaps/shape/knn_graph.h"

namespace cmaps::sync_internal {
namespace {

constexpr int kChunk = 1024;  // slots per partial sum

// CSR inverse of a label list: for every label value, the slots that carry it.
void InvertLabels(int num_labels, int slot_begin, int slot_end,
                  const std::vector<int>& labels, std::vector<int>* offsets,
                  std::vector<int>* slots) {
  offsets->assign(num_labels + 1, 0);
  for (int a = slot_begin; a < slot_end; ++a) ++(*offsets)[labels[a] + 1];
  for (int v = 0; v < num_labels; ++v) (*offsets)[v + 1] += (*offsets)[v];
  slots->resize(slot_end - slot_begin);
  std::vector<int> fill(offsets->begin(), offsets->end() - 1);
  for (int a = slot_begin; a < slot_end; ++a) (*slots)[fill[labels[a]]++] = a;
}

}  // namespace

JointProblem::JointProblem(const JointProblemSetup& setup,
                           const std::vector<JointCandidates>& x_candidates,
                           const std::vector<JointCandidates>& y_candidates)
    : radius_(setup.radius), lambda_(setup.lambda), mu_(setup.mu) {
  const std::span<const Shape> shapes = setup.shapes;
  const int n = static_cast<int>(shapes.size());
  const int b = setup.base;
  const Shape& base = shapes[b];
  base_size_ = base.num_samples();
  base_dist_ = base.distances.data();
  reg_coef_ = setup.normalize_regularization ? 1.0 / base_size_ : 1.0;

  // A_b (eq 11) as an undirected multigraph: the pair term of the directed edge
  // (s, s') contributes to the gradient at s and at s'.
  const KnnGraph knn(base.distances, setup.neighbors);
  nb_coef_ = knn.num_edges() > 0 ? 1.0 / knn.num_edges() : 0.0;
  adj_offsets_.assign(base_size_ + 1, 0);
  for (int s = 0; s < knn.num_points(); ++s) {
    for (const int q : knn.neighbors(s)) {
      ++adj_offsets_[s + 1];
      ++adj_offsets_[q + 1];
    }
  }
  for (int s = 0; s < base_size_; ++s) adj_offsets_[s + 1] += adj_offsets_[s];
  adj_points_.resize(adj_offsets_.back());
  adj_dist_.resize(adj_offsets_.back());
  {
    std::vector<int> fill(adj_offsets_.begin(), adj_offsets_.end() - 1);
    for (int s = 0; s < knn.num_points(); ++s) {
      for (const int q : knn.neighbors(s)) {
        const float d = base.distances(s, q);
        adj_points_[fill[s]] = q;
        adj_dist_[fill[s]++] = d;
        adj_points_[fill[q]] = s;
        adj_dist_[fill[q]++] = d;
      }
    }
  }

  // Rows: for every non-base shape, the M_b rows of X_bi then the M_i rows of Y_ib.
  other_of_.assign(n, -1);
  row_offsets_.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    if (i == b) continue;
    other_of_[i] = static_cast<int>(others_.size());
    Other o;
    o.shape = i;
    o.size = shapes[i].num_samples();
    o.dist = shapes[i].distances.data();
    for (const RowKind kind : {RowKind::kX, RowKind::kY}) {
      const JointCandidates& c = kind == RowKind::kX ? x_candidates[i] : y_candidates[i];
      (kind == RowKind::kX ? o.x_row0 : o.y_row0) = num_rows();
      for (int r = 0; r < c.rows(); ++r) {
        const int row = num_rows();
        row_kind_.push_back(kind);
        row_other_.push_back(other_of_[i]);
        row_point_.push_back(r);
        for (int a = c.offsets[r]; a < c.offsets[r + 1]; ++a) {
          slot_row_.push_back(row);
          label_.push_back(c.labels[a]);
          initial_.push_back(c.values[a]);
        }
        row_offsets_.push_back(num_slots());
      }
    }
    others_.push_back(std::move(o));
  }

  // Inverse candidate lists.
  for (Other& o : others_) {
    const int x_begin = row_offsets_[o.x_row0];
    const int x_end = row_offsets_[o.x_row0 + base_size_];
    const int y_end = row_offsets_[o.y_row0 + o.size];
    InvertLabels(o.size, x_begin, x_end, label_, &o.inv_x_offsets, &o.inv_x_slots);
    InvertLabels(base_size_, x_end, y_end, label_, &o.inv_y_offsets, &o.inv_y_slots);
  }

  // Initial maps: align_1 as unary terms, align_2 as pair maps (eq 10).
  unary_.assign(num_slots(), 0.0);
  for (const InitialMap& m : setup.initial->maps()) {
    if (m.source == b && m.target != b) {
      const Other& o = others_[other_of_[m.target]];
      const double coef = m.weight / base_size_;
      for (int s = 0; s < base_size_; ++s) {
        const int image = m.map[s];
        if (image == kUnmapped) continue;
        for (int a = row_begin(o.x_row0 + s); a < row_end(o.x_row0 + s); ++a) {
          if (Distance(o, label_[a], image) <= radius_) unary_[a] += coef;
        }
      }
    } else if (m.target == b && m.source != b) {
      const Other& o = others_[other_of_[m.source]];
      const double coef = m.weight / o.size;
      for (int t = 0; t < o.size; ++t) {
        const int image = m.map[t];
        if (image == kUnmapped) continue;
        for (int a = row_begin(o.y_row0 + t); a < row_end(o.y_row0 + t); ++a) {
          if (BaseDistance(label_[a], image) <= radius_) unary_[a] += coef;
        }
      }
    } else if (m.source != b && m.target != b) {
      const int from = other_of_[m.source];
      const int to = other_of_[m.target];
      const double coef = m.weight / base_size_;
      others_[from].out_pairs.push_back({to, coef, &m.map});
      others_[to].in_pairs.push_back({from, coef, &m.map});
    }
  }
  RecordPairs();
}

// Visits the potential partners b of one slot, in a fixed order, calling
// visit(b, term, coef, factor): coef is the pair's coefficient in its (unweighted)
// term and factor = near(test) its 0/1 factor of eqs 10-12, test() computing that
// factor from the distances (against r). Callers use the factor without a branch: it
// is 0 or 1 at random, and a mispredicted branch per pair would cost more than the
// multiplication. The constructor runs this once with near = "evaluate test() and
// record it as a bit"; afterwards near only reads the bits, so the distance matrices
// are not touched again.
template <typename Near, typename Visit>
void JointProblem::ForEachPartner(int slot, Near&& near, Visit&& visit) const {
  const int row = slot_row_[slot];
  const Other& o = others_[row_other_[row]];
  const int p = row_point_[row];
  const int l = label_[slot];
  if (row_kind_[row] == RowKind::kX) {
    // X_bi(s = p) = t = l.
    // align_2(X_bi, Y_jb): the rows t' of Y_jb that take s, near X_ij^init(t).
    for (const PairMap& pm : o.out_pairs) {
      const int u = (*pm.map)[l];
      if (u == kUnmapped) continue;
      const Other& j = others_[pm.other];
      for (int k = j.inv_y_offsets[p]; k < j.inv_y_offsets[p + 1]; ++k) {
        const int a = j.inv_y_slots[k];
        visit(a, Term::kAlignPairs, pm.coef,
              near([&] { return Distance(j, row_point_[slot_row_[a]], u) <= radius_; }));
      }
    }
    // F_nb: the neighbours s' of s in A_b, with X_bi(s') = t' at a similar distance.
    for (int e = adj_offsets_[p]; e < adj_offsets_[p + 1]; ++e) {
      const int q = o.x_row0 + adj_points_[e];
      for (int a = row_offsets_[q]; a < row_offsets_[q + 1]; ++a) {
        visit(a, Term::kNeighbors, nb_coef_, near([&] {
                return std::abs(adj_dist_[e] - Distance(o, l, label_[a])) <= radius_;
              }));
      }
    }
    // F_reg: Y_ib(t) near s.
    const int q = o.y_row0 + l;
    for (int a = row_offsets_[q]; a < row_offsets_[q + 1]; ++a) {
      visit(a, Term::kRegularization, reg_coef_,
            near([&] { return BaseDistance(label_[a], p) <= radius_; }));
    }
  } else {
    // Y_ib(t = p) = s = l.
    // align_2(X_bj, Y_ib): X_bj(s) = t1 with X_ji^init(t1) near t.
    for (const PairMap& pm : o.in_pairs) {
      const Other& j = others_[pm.other];
      const int q = j.x_row0 + l;
      for (int a = row_offsets_[q]; a < row_offsets_[q + 1]; ++a) {
        visit(a, Term::kAlignPairs, pm.coef, near([&] {
                const int u = (*pm.map)[label_[a]];
                return u != kUnmapped && Distance(o, p, u) <= radius_;
              }));
      }
    }
    // F_reg: the points s' with X_bi(s') = t, near s.
    for (int k = o.inv_x_offsets[p]; k < o.inv_x_offsets[p + 1]; ++k) {
      const int a = o.inv_x_slots[k];
      visit(a, Term::kRegularization, reg_coef_,
            near([&] { return BaseDistance(l, row_point_[slot_row_[a]]) <= radius_; }));
    }
  }
}

template <typename Visit>
void JointProblem::ForEachRecordedPartner(int slot, Visit&& visit) const {
  const uint64_t* words = bits_.data() + word_offsets_[slot];
  int64_t k = 0;
  ForEachPartner(
      slot,
      [&](auto&&) {
        const bool value = (words[k >> 6] >> (k & 63)) & 1;
        ++k;
        return value;
      },
      visit);
}

void JointProblem::RecordPairs() {
  // Pass 1: the number of potential partners of every slot; each slot's bits start on
  // a fresh word so that pass 2 can fill slots in parallel.
  const int slots = num_slots();
  word_offsets_.assign(slots + 1, 0);
  const auto ignore = [](int, Term, double, bool) {};
#pragma omp parallel for schedule(static, 256) if (slots >= kJointParallelSlots)
  for (int a = 0; a < slots; ++a) {
    int64_t count = 0;
    ForEachPartner(
        a,
        [&](auto&&) {
          ++count;
          return false;
        },
        ignore);
    word_offsets_[a + 1] = (count + 63) / 64;
  }
  for (int a = 0; a < slots; ++a) word_offsets_[a + 1] += word_offsets_[a];
  bits_.assign(word_offsets_.back(), 0);
  // Pass 2: the 0/1 factors themselves.
#pragma omp parallel for schedule(static, 256) if (slots >= kJointParallelSlots)
  for (int a = 0; a < slots; ++a) {
    uint64_t* words = bits_.data() + word_offsets_[a];
    int64_t k = 0;
    ForEachPartner(
        a,
        [&](auto&& test) {
          const bool value = test();
          if (value) words[k >> 6] |= uint64_t{1} << (k & 63);
          ++k;
          return value;
        },
        ignore);
  }
}

SlotTerms JointProblem::Terms(int slot, std::span<const double> x) const {
  double sums[3] = {0.0, 0.0, 0.0};
  ForEachRecordedPartner(slot, [&](int b, Term term, double coef, bool factor) {
    sums[static_cast<int>(term)] += static_cast<double>(factor) * coef * x[b];
  });
  return {sums[0], sums[1], sums[2]};
}

double JointProblem::Gradient(int slot, std::span<const double> x) const {
  const double weight[3] = {1.0, lambda_, mu_};
  double sum = unary_[slot];
  ForEachRecordedPartner(slot, [&](int b, Term term, double coef, bool factor) {
    sum += static_cast<double>(factor) * weight[static_cast<int>(term)] * coef * x[b];
  });
  return sum;
}

void JointProblem::AddPartners(int slot, double scale, std::span<double> gradient) const {
  const double weight[3] = {scale, scale * lambda_, scale * mu_};
  ForEachRecordedPartner(slot, [&](int b, Term term, double coef, bool factor) {
    if (factor) gradient[b] += weight[static_cast<int>(term)] * coef;
  });
}

void JointProblem::Gradient(std::span<const double> x, std::span<double> gradient) const {
  const int slots = num_slots();
#pragma omp parallel for schedule(static, 256) if (slots >= kJointParallelSlots)
  for (int a = 0; a < slots; ++a) gradient[a] = Gradient(a, x);
}

double JointProblem::ObjectiveFromGradient(std::span<const double> x,
                                           std::span<const double> gradient) const {
  // Fixed chunks summed in order: the same result for any number of threads.
  const int slots = num_slots();
  const int chunks = (slots + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
#pragma omp parallel for schedule(static) if (slots >= kJointParallelSlots)
  for (int c = 0; c < chunks; ++c) {
    const int end = std::min(slots, (c + 1) * kChunk);
    double sum = 0.0;
    for (int a = c * kChunk; a < end; ++a) sum += x[a] * (gradient[a] + unary_[a]);
    partial[c] = sum;
  }
  double sum = 0.0;
  for (const double p : partial) sum += p;
  return 0.5 * sum;
}

JointObjectiveTerms JointProblem::Evaluate(std::span<const double> x) const {
  const int slots = num_slots();
  const int chunks = (slots + kChunk - 1) / kChunk;
  std::vector<JointObjectiveTerms> partial(chunks);
#pragma omp parallel for schedule(static) if (slots >= kJointParallelSlots)
  for (int c = 0; c < chunks; ++c) {
    JointObjectiveTerms& f = partial[c];
    const int end = std::min(slots, (c + 1) * kChunk);
    for (int a = c * kChunk; a < end; ++a) {
      if (x[a] == 0.0) continue;
      const SlotTerms t = Terms(a, x);
      if (row_kind_[slot_row_[a]] == RowKind::kX) {
        f.align_forward += unary_[a] * x[a];
      } else {
        f.align_backward += unary_[a] * x[a];
      }
      // Every pair is seen from both of its slots.
      f.align_pairs += 0.5 * x[a] * t.align_pairs;
      f.neighbors += 0.5 * x[a] * t.neighbors;
      f.regularization += 0.5 * x[a] * t.regularization;
    }
  }
  JointObjectiveTerms terms;
  for (const JointObjectiveTerms& f : partial) {
    terms.align_forward += f.align_forward;
    terms.align_backward += f.align_backward;
    terms.align_pairs += f.align_pairs;
    terms.neighbors += f.neighbors;
    terms.regularization += f.regularization;
  }
  terms.total = terms.align() + lambda_ * terms.neighbors + mu_ * terms.regularization;
  return terms;
}

}  // namespace cmaps::sync_internal
