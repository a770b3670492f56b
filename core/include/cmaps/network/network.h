// The hub-and-spoke correspondence network (Sec. 5): the chosen subset M_seed of the
// base maps M_B, the graph G it induces (eq 14) and the query index that answers
// phi_ij(s) = argmin_{t in S_j} dist_G(s, t) (eq 15). Build once, query many: a Network
// is immutable after construction and its query methods are const and thread-safe.
//
// M_seed (Secs. 5.1, 5.3). A map pair is (b, j): X_bj (base samples -> S_j) and Y_jb
// (S_j -> base samples), for every base b and j != b. Its weight is 1 / align_2(X_bj,
// Y_jb), align_2 counting the base samples s with d_b(Y_jb(X_bj(s)), s) <= 2 sigma
// (+inf when none is). M_seed starts as a minimum spanning tree of M_B (Kruskal; ties by
// (base, shape)); tree pairs are never removed, so every shape stays connected. The other
// pairs are tried in increasing weight and kept only if, with the pair added,
//   qual_cycle(Phi) <= max_cycle_quality (eq 16, on the fixed cycle sample), and
//   the neighbour criterion decreases strictly.
// The neighbour criterion is, by default, the mean over maps of the per-map qual_nb
// (compare_max_neighbor_quality = false). Eq 17 takes the max over the n(n-1) maps: a
// single worst map then decides every test, and a pair that improves most maps but not
// that one is refused, while the mean responds to every map it changes. Set the option
// to true for the paper's literal max.
//
// Cost. Eq 14 weights of all pairs are computed once. The greedy keeps, for every target
// shape, the distances of all vertices of G (build-time memory n^2 M x 8 bytes: 42 MB
// at 100 x 512) and updates them by decrease-only Dijkstra when a candidate's edges are
// added (undone when it is refused), in parallel over targets (OpenMP). The per-map
// neighbour sums change by differences over the kNN edges touching the samples whose
// image changed; only the sampled cycles through a changed map are re-evaluated. The
// final index is rebuilt from scratch from M_seed (QueryIndex::Build). The work per
// candidate is that of the vertices whose distances decrease, up to O(n^2 M log) when a
// new base-to-base bridge reroutes everything; max_candidates bounds the loop.
#ifndef CMAPS_NETWORK_NETWORK_H_
#define CMAPS_NETWORK_NETWORK_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/network/query_index.h"
#include "cmaps/shape/knn_graph.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/joint_optimization.h"

namespace cmaps {

struct NetworkOptions {
  int edge_neighbors = 32;         // k of N(s) in eq 14
  int quality_neighbors = 6;       // k of A_i in eq 17
  double max_cycle_quality = 3.0;  // accept a pair only if qual_cycle <= this (Sec. 5.3)
  double alignment_radius_sigmas = 2.0;  // align_2 radius of the MST weights (Sec. 5.1)
  double hop_cost = 1e-4;         // added to every eq 14 weight (see edge_weights.h),
                                  // normalised distance units
  int max_sampled_cycles = 1500;  // per cycle length (see quality.h)
  // The greedy of Sec. 5.3 measures its criteria on the maps into |T| target shapes and
  // its cycles among them, |T| = min(n, max(4, greedy_target_budget / n)), drawn with
  // `seed`: a candidate updates |T| distance columns of O(n |B| M) work each, so its
  // cost stays bounded as n grows (every shape up to n = 48 by default). 0: every shape.
  int greedy_target_budget = 2400;
  uint64_t seed = 20121106;                   // of the cycle sample
  bool augment = true;                        // false: M_seed is the MST alone
  bool compare_max_neighbor_quality = false;  // true: eq 17's max instead of the mean
  // false (the paper): a pair is refused whenever qual_cycle > max_cycle_quality, so a
  // tree that already exceeds the bound is never augmented. true: the bound is
  // max(max_cycle_quality, current qual_cycle), i.e. beyond the paper's bound a pair
  // may not make cycles worse.
  bool relax_cycle_bound = false;
  int max_candidates = -1;  // cap on the pairs tried by the greedy; -1: all
  absl::Status Validate() const;
};

// One map pair of M_seed and the eq 14 weights of its edges.
struct SeedPair {
  int base = 0;                  // S_b
  int shape = 0;                 // S_j, j != b
  double align_weight = 0.0;     // 1 / align_2(X_bj, Y_jb), +inf when align_2 = 0
  bool in_tree = false;          // from the spanning tree (else accepted by the greedy)
  PointMap x;                    // X_bj: M_b entries, samples of S_j or kUnmapped
  PointMap y;                    // Y_jb: M_j entries, samples of S_b or kUnmapped
  std::vector<float> x_weights;  // omega(u, X_bj(u)), +inf where unmapped
  std::vector<float> y_weights;  // omega(s, Y_jb(s)), +inf where unmapped
};

struct NetworkSummary {
  int num_shapes = 0;
  int num_bases = 0;
  int num_pairs = 0;  // |M_B|
  int tree_pairs = 0;
  int candidates_considered = 0;
  int candidates_accepted = 0;
  int rejected_by_cycle = 0;     // qual_cycle above max_cycle_quality
  int rejected_by_neighbor = 0;  // neighbour criterion did not decrease
  // Greedy criteria (sampled cycles) for the tree alone and for the final M_seed.
  double cycle_before = 0.0, cycle_after = 0.0;        // eq 16
  double neighbor_before = 0.0, neighbor_after = 0.0;  // the compared criterion
  int sampled_two_cycles = 0, sampled_three_cycles = 0;
  bool cycles_sampled = false;
  double weights_seconds = 0.0;  // eq 14 and align_2 for all pairs
  double greedy_seconds = 0.0;   // initial columns + augmentation
  double index_seconds = 0.0;    // final QueryIndex::Build
  double total_seconds = 0.0;
  double cpu_seconds = 0.0;         // process CPU time over the build (all threads)
  double greedy_cpu_seconds = 0.0;  // process CPU time of the augmentation loop
  // State of the greedy: distance columns (at base points), their scratch, per-map
  // sums, the sampled cycles' maps and G's edge lists.
  size_t greedy_bytes = 0;
  size_t network_bytes = 0;  // Network::MemoryBytes of the result
  int pairs_reused = 0;      // weights taken from a NetworkCache
  std::string BriefReport() const;
};

class Network {
 public:
  Network() = default;

  // Builds G and the index from explicit pairs (validated: ids, sizes, images, weights
  // finite and > 0 where mapped, every pair's base listed in base_shapes, no duplicate
  // (base, shape)).
  static absl::StatusOr<Network> Create(std::vector<int> sample_counts,
                                        std::vector<int> base_shapes,
                                        std::vector<SeedPair> seed);

  int num_shapes() const { return index_.layout().num_shapes(); }
  int num_samples(int shape) const { return index_.layout().num_samples(shape); }
  const std::vector<int>& sample_counts() const {
    return index_.layout().sample_counts();
  }
  const std::vector<int>& base_shapes() const { return index_.layout().base_shapes(); }
  const std::vector<SeedPair>& seed() const { return seed_; }
  const QueryIndex& index() const { return index_; }

  // phi_ij(s) (eq 15), its dist_G and, when with_route, the shapes its path visits.
  // See QueryIndex.
  absl::StatusOr<PointLookup> Lookup(int i, int s, int j, bool with_route = false) const {
    return index_.Lookup(i, s, j, with_route);
  }
  absl::StatusOr<PointMap> MapSamples(int i, int j) const {
    return index_.MapSamples(i, j);
  }
  // Index plus the maps and weights of M_seed.
  size_t MemoryBytes() const;

 private:
  std::vector<SeedPair> seed_;
  QueryIndex index_;
};

// The work of BuildNetwork that stays valid when a base is added (the base loop of
// pipeline/consistent_maps.h calls it after every base): eq 14's kNN graphs N(s) and
// the eq 14 / align_2 weights of every pair weighed so far. A pair is taken from here
// only when its X_bj and Y_jb are the ones given again; the cache is emptied when sigma
// or the weight options change. Results are the same with or without it, bit for bit.
struct NetworkCache {
  int edge_neighbors = -1;
  double sigma = 0.0, hop_cost = 0.0, alignment_radius_sigmas = 0.0;
  std::vector<KnnGraph> knn;      // per shape
  std::vector<SeedPair> weighed;  // sorted by (base, shape); in_tree unset
  size_t MemoryBytes() const;
};

// Sec. 5 end to end: eq 14 weights, MST, greedy augmentation, index.
//   shapes: distances (M_i x M_i) are used; bases: one entry per base shape, with x[j]
//   (M_b entries) and y[j] (M_j entries) for every j != base (entries for the base
//   itself ignored); sigma > 0: CollectionSigma(shapes). InvalidArgument on inputs that
//   do not fit.
absl::StatusOr<Network> BuildNetwork(std::span<const Shape> shapes,
                                     const std::vector<BaseMaps>& bases, double sigma,
                                     const NetworkOptions& options,
                                     NetworkSummary* summary = nullptr,
                                     NetworkCache* cache = nullptr);

}  // namespace cmaps

#endif  // CMAPS_NETWORK_NETWORK_H_
