// State of the greedy augmentation of M_seed (Sec. 5.3): the distance columns of G for
// every target shape, the per-map neighbour sums and the sampled cycles, all updated
// incrementally when a candidate map pair is tried, and restored when it is refused.
#ifndef CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_
#define CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_

#include <span>
#include <vector>

#include "cmaps/network/network.h"
#include "cmaps/shape/knn_graph.h"
#include "network/internal/quality_terms.h"
#include "network/internal/target_column.h"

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
  // Adds the edges of one candidate pair; keeps them when the acceptance rule holds.
  Outcome Try(std::span<const GraphEdge> edges);

  const SeedCriteria& criteria() const { return criteria_; }
  int num_two_cycles() const { return static_cast<int>(two_.size()); }
  int num_three_cycles() const { return static_cast<int>(three_.size()); }
  bool cycles_sampled() const { return sampled_; }
  size_t MemoryBytes() const;

 private:
  std::span<const int> Phi(int i, int j) const;
  // Adds to *sum the change of the neighbour terms of phi_ij when the samples in
  // `changed` (global vertex, previous image) took their current images.
  void NeighborDelta(int i, int j, std::span<const std::pair<int, int>> changed,
                     TermSum* sum) const;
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
  ReverseGraph graph_;
  bool parallel_;
  std::vector<TargetColumn> columns_;
  // n x n sums of the neighbour terms per map. Updated by differences over the edges of
  // A_i touching the samples whose image changed, so `max` is not maintained here (the
  // acceptance rule only uses the means).
  std::vector<TermSum> map_sums_;
  std::vector<Cycle> two_, three_;
  std::vector<TermSum> two_sums_, three_sums_;
  bool sampled_ = false;
  SeedCriteria criteria_;
};

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_SEED_SEARCH_H_
