// State of the greedy augmentation of M_seed (Sec. 5.3): the distance columns of G for
// the target shapes T (at base points only: |T| |B| M entries, see base_column.h), the
// neighbour sums of the maps into T and the sampled cycles among T, all updated
// incrementally when a candidate map pair is tried, and restored when it is refused.
// T is every shape or a uniform sample (NetworkOptions::greedy_target_budget;
// (DECISIONS.md, "the greedy's criteria on sampled targets").
#ifndef CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_
#define CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_

#include <memory>
#include <span>
#include <vector>

#include "cmaps/maps/point_map.h"
#include "cmaps/network/network.h"
#include "cmaps/shape/knn_graph.h"
#include "network/internal/base_column.h"
#include "network/internal/greedy_graph.h"
#include "network/internal/quality_terms.h"

namespace cmaps::network_internal {

// The two numbers the acceptance rule looks at.
struct SeedCriteria {
  double cycle = 0.0;     // eq 16 over the cycle sample
  double neighbor = 0.0;  // mean (or max, eq 17) over maps of the per-map qual_nb
};

class SeedSearch {
 public:
  // `layout` must outlive the search. Starts with an empty G; call Start().
  SeedSearch(std::span<const Shape> shapes, const VertexLayout& layout, double sigma,
             const NetworkOptions& options);

  // G := the tree edges; full solves and full quality.
  void Start(std::span<const GraphEdge> tree_edges);

  enum class Outcome { kAccepted, kRefusedCycle, kRefusedNeighbor };
  // Adds the edges of one candidate pair (S_b, S_shape); keeps them when the acceptance
  // rule holds. When T is a sample, the cycle test also covers the cycles through
  // `shape` among T (CyclesThrough), which the sample of T would mostly miss.
  Outcome Try(std::span<const GraphEdge> edges, int shape);

  const SeedCriteria& criteria() const { return criteria_; }
  int num_two_cycles() const { return static_cast<int>(two_.size()); }
  int num_three_cycles() const { return static_cast<int>(three_.size()); }
  // T, sorted: the shapes j whose maps phi_ij the criteria measure.
  const std::vector<int>& targets() const { return targets_; }
  bool cycles_sampled() const { return sampled_; }
  // Columns, scratch, per-map sums and the graph's edge lists.
  size_t MemoryBytes() const;

  // phi_ij on every sample of S_i in the current state (i != j, j in T): what the
  // criteria measure. For tests and for the cycle terms.
  PointMap Map(int i, int j) const;

 private:
  // Adds to *sum the change of the neighbour terms of phi_ij when the samples in
  // `changed` (global vertex, previous image) took their current images, and writes
  // those images into *cycle_map when not null.
  void NeighborDelta(int i, int j, std::span<const std::pair<int, int>> changed,
                     TermSum* sum, PointMap* cycle_map) const;
  // Column k after the candidate's `edges` were added to the graph: the neighbour sums
  // of the maps into targets_[k] whose images changed (into `maps`, marked in
  // `affected`) and the cycle maps, logged for the undo. `changed` is scratch.
  void UpdateColumn(int k, std::span<const GraphEdge> edges, ColumnScratch& scratch,
                    std::vector<std::pair<int, int>>& changed, std::vector<TermSum>& maps,
                    std::vector<char>& affected);
  TermSum CycleSum(const Cycle& c) const;
  // The worst mean over the cycles (i, t) and (i, t, t') for t != t' in T \ {i}, eq 16's
  // terms on S_i; `into_i` is a column of target i on the current graph.
  double CyclesThrough(int i, const BaseColumn& into_i) const;
  // Index of the map phi_ij (j in T) in the n x |T| tables.
  size_t MapIndex(int i, int j) const {
    return static_cast<size_t>(i) * targets_.size() + target_slot_[j];
  }
  const PointMap& CycleMap(int i, int j) const {
    return cycle_maps_[cycle_slot_[MapIndex(i, j)]];
  }
  // At least `threads` scratch buffers (called by one thread of a parallel region).
  void EnsureScratch(int threads);
  SeedCriteria Criteria(const std::vector<TermSum>& maps, const std::vector<TermSum>& two,
                        const std::vector<TermSum>& three) const;

  std::span<const Shape> shapes_;
  const VertexLayout& layout_;
  double sigma_;
  NetworkOptions options_;
  int n_;
  std::vector<KnnGraph> knn_;
  // reverse_[i][n]: the samples s of S_i with n among their neighbours in knn_[i].
  std::vector<std::vector<std::vector<int>>> reverse_;
  GreedyGraph graph_;
  bool parallel_;
  std::vector<int> targets_;         // T
  std::vector<int> target_slot_;     // per shape, its index in T or -1
  std::vector<BaseColumn> columns_;  // per target, in the order of T
  std::vector<std::unique_ptr<ColumnScratch>> scratch_;  // one per OpenMP thread
  // n x |T| sums of the neighbour terms per map (MapIndex). Updated by differences over
  // the edges of A_i touching the samples whose image changed, so `max` is not maintained
  // here (the acceptance rule only uses the means).
  std::vector<TermSum> map_sums_;
  std::vector<Cycle> two_, three_;
  std::vector<TermSum> two_sums_, three_sums_;
  // The maps that the sampled cycles read, kept whole (at most 5 max_sampled_cycles of
  // them, whatever n): cycle_slot_[MapIndex(i, j)] is phi_ij's index in cycle_maps_, or
  // -1.
  // Updated from the changed samples of each column and restored on refusal.
  std::vector<int> cycle_slot_;
  std::vector<PointMap> cycle_maps_;
  // Per column, the images of cycle_maps_ that the last Try changed, as they were.
  struct CycleUndo {
    int slot, sample, before;
  };
  std::vector<std::vector<CycleUndo>> cycle_undo_;
  bool sampled_ = false;
  SeedCriteria criteria_;
};

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_
