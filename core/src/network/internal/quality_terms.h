// Kernels of the quality measures (eqs 16-17) shared by EvaluateQuality and the greedy
// augmentation of M_seed: per-map neighbour terms, per-cycle terms, the cycle sample,
// and the aggregation into a QualityReport. See cmaps/network/quality.h.
#ifndef CMAPS_NETWORK_INTERNAL_QUALITY_TERMS_H_
#define CMAPS_NETWORK_INTERNAL_QUALITY_TERMS_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "cmaps/network/quality.h"
#include "cmaps/shape/knn_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps::network_internal {

// Sum, max and count of terms already divided by sigma.
struct TermSum {
  double sum = 0.0;
  double max = 0.0;
  int64_t count = 0;
  int64_t unmapped = 0;
  // The mean of the measured terms; +infinity when every term was unmapped (a map or a
  // cycle that maps nothing is the worst, never perfect), 0 when there were no terms at
  // all (nothing to measure, e.g. a kNN graph without edges).
  double mean() const {
    if (count > 0) return sum / static_cast<double>(count);
    return unmapped > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  }
  void Merge(const TermSum& o);
};

// A cycle starting at shape a: (a, b) when c < 0, else (a, b, c).
struct Cycle {
  int a = 0, b = 0, c = -1;
};

// Terms |d_i(s,s') - d_j(phi(s), phi(s'))| / sigma over the directed edges of a_i.
TermSum NeighborTerms(const Eigen::MatrixXf& di, const KnnGraph& a_i,
                      const Eigen::MatrixXf& dj, std::span<const int> phi, double sigma);

// Terms d_a(s, s') / sigma along phi_ab, phi_ba (2-cycle, third empty) or
// phi_ab, phi_bc, phi_ca.
TermSum CycleTerms(const Eigen::MatrixXf& da, std::span<const int> first,
                   std::span<const int> second, std::span<const int> third, double sigma);

// All ordered cycles of `length` (2 or 3) over n shapes when there are at most
// max_count, else max_count distinct ones drawn uniformly with `seed`; sorted.
std::vector<Cycle> ChooseCycles(int n, int length, int max_count, uint64_t seed,
                                int64_t* total);

// The greedy's targets T (NetworkOptions::greedy_target_budget): the shapes 0..n-1 when
// budget == 0 or n <= max(4, budget / n), else that many distinct ones drawn uniformly
// with `seed`; sorted.
std::vector<int> ChooseTargets(int n, int budget, uint64_t seed);

// Phi as a lookup: phi(i, j) is phi_ij over the M_i samples of S_i, i != j.
using PhiView = std::function<std::span<const int>(int, int)>;

TermSum EvaluateCycle(std::span<const Shape> shapes, const PhiView& phi, const Cycle& c,
                      double sigma);

// The report from per-map sums (map_sums[i * n + j], diagonal ignored) and the sums of
// the evaluated cycles.
QualityReport Aggregate(int n, const std::vector<TermSum>& map_sums,
                        const std::vector<Cycle>& two,
                        const std::vector<TermSum>& two_sums,
                        const std::vector<Cycle>& three,
                        const std::vector<TermSum>& three_sums, int64_t total_two,
                        int64_t total_three, double sigma);

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_QUALITY_TERMS_H_
