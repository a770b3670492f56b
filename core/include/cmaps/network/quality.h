// Quality of the complete set of maps Phi = {phi_ij} (Sec. 5.3, eqs 16-17) and the
// statistics of the paper's Table 1 (Sec. 6.1, evaluation protocol).
//
// sigma. The paper defines sigma_i twice (0.05 x mean maximum distance, Sec. 3.2; 0.05 x
// mean inter-point distance of S_i, Sec. 5.3). cmaps uses ONE value everywhere:
// sigma = CollectionSigma(shapes), 0.05 times the mean over shapes of the maximum
// inter-sample distance, in the normalised units of Shape::distances; sigma_i = sigma.
//
// Terms (all divided by sigma):
//   cycle term   qual_cycle(s, c) = d_i(s, s') with s' the image of s along the cycle c
//                (2-cycles phi_ji o phi_ij, 3-cycles phi_ki o phi_jk o phi_ij, i, j, k
//                distinct; c "starts at" S_i).
//   nb term      qual_nb(X_ij, s, s') = |d_i(s, s') - d_j(phi_ij(s), phi_ij(s'))| for
//                the directed edges (s, s') of the k = 6 kNN graph A_i, i != j.
// Per cycle, the mean over s is eq 16's inner term; per map, the mean over A_i is eq
// 17's.
//   qual_cycle(Phi) = max over cycles of the per-cycle mean                    (eq 16)
//   qual_nb(Phi)    = max over maps of the per-map mean                        (eq 17)
// Table 1 (Sec. 6.1: "removing both maxima and the average"): the mean and the max of
// the individual terms. The cycle mean weighs 2- and 3-cycles equally:
// 0.5 mean(2-cycle terms) + 0.5 mean(3-cycle terms) (plain mean when one kind is empty).
//
// Sampling. There are n(n-1) 2-cycles and n(n-1)(n-2) 3-cycles (O(n^3 M) to evaluate
// all). When a kind has more than max_sampled_cycles cycles, a fixed sample of that many
// distinct cycles, drawn uniformly with `seed`, is evaluated instead (all cycles up to
// n = 12 with the default 1500; 2-cycles exhaustively up to n = 39). Maxima over a sample
// are lower bounds of the true maxima. Points whose image is kUnmapped somewhere along a
// map or cycle are left out of that term (counted in unmapped_terms); a map or cycle all
// of whose terms are left out has the per-map / per-cycle mean +infinity (the worst, not
// a perfect 0), so qual_nb, qual_cycle, mean_map_nb and the per-shape maxima are then
// +infinity too. The Table 1 statistics stay over the terms that exist (infinite only
// when no term exists at all).
#ifndef CMAPS_NETWORK_QUALITY_H_
#define CMAPS_NETWORK_QUALITY_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

class Network;

struct QualityOptions {
  int neighbors = 6;              // k of the kNN graph A_i (eq 17)
  int max_sampled_cycles = 1500;  // per cycle length; all cycles when there are fewer
  uint64_t seed = 20121106;       // of the cycle sample
  absl::Status Validate() const;
};

struct QualityStats {
  double mean = 0.0;
  double max = 0.0;
};

struct ShapeQuality {
  QualityStats neighbor;   // terms of the maps phi_ij leaving S_i (j != i)
  QualityStats cycle;      // terms of the (sampled) cycles starting at S_i
  double map_max = 0.0;    // max over the maps leaving S_i of the per-map mean
  double cycle_max = 0.0;  // max over the cycles starting at S_i of the per-cycle mean
};

struct QualityReport {
  // The Table 1 columns, in units of sigma.
  QualityStats neighbor;
  QualityStats cycle;
  // Eqs 16 and 17, and the mean over maps of the per-map mean (the value the greedy
  // augmentation of M_seed compares by default).
  double qual_cycle = 0.0;
  double qual_nb = 0.0;
  double mean_map_nb = 0.0;
  std::vector<ShapeQuality> per_shape;
  int num_maps = 0;
  int num_two_cycles = 0;    // evaluated
  int num_three_cycles = 0;  // evaluated
  int64_t total_two_cycles = 0;
  int64_t total_three_cycles = 0;
  bool cycles_sampled = false;
  int64_t unmapped_terms = 0;
  double sigma = 0.0;
  std::string BriefReport() const;
};

// Evaluates every phi_ij of `network` (from its query index). `shapes` must be the
// shapes the network was built on (same count and sample counts); sigma > 0 should be
// CollectionSigma(shapes). Memory: the maps are streamed, one per thread at a time for
// eq 17, and only those of the sampled cycles are kept for eq 16 (at most
// 2 + 3 per sampled cycle), never all n^2 of them.
absl::StatusOr<QualityReport> EvaluateQuality(const Network& network,
                                              std::span<const Shape> shapes, double sigma,
                                              const QualityOptions& options = {});

// Same statistics for explicit maps: phi[i * n + j] is phi_ij (M_i entries; the diagonal
// is ignored and taken as the identity). For testing and for maps from other sources.
absl::StatusOr<QualityReport> EvaluateMapQuality(std::span<const Shape> shapes,
                                                 const std::vector<std::vector<int>>& phi,
                                                 double sigma,
                                                 const QualityOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_NETWORK_QUALITY_H_
