// The neighbour-preservation objective F of eq 6 and its gradient, evaluated only over
// the supports of the rows of a soft map (never an M x M block per pair):
//   F = sum over directed edges (s, s') of A_S of
//       sum_{t in supp(s), t' in supp(s')} C(s,t) K(s,s',t,t') C(s',t'),
//   K(s,s',t,t') = exp(-(d_S(s,s') - d_T(t,t'))^2 / (2 sigma^2)).
// K is symmetric under (s,t) <-> (s',t'), so with w(s,s') = [s' in kNN(s)] +
// [s in kNN(s')] (1 or 2 directed edges per undirected one),
//   F = sum over undirected edges {s, s'} of w(s,s') C(s,.) K C(s',.)^T,
//   dF/dC(s,t) = sum_{s'} w(s,s') sum_{t'} K(s,s',t,t') C(s',t').
// Every undirected edge's kernel block is computed once per evaluation.
//
// The kernel is evaluated in single precision by KernelExpNeg below, a branch-free
// function that gives the same value for the same argument wherever it is called, so
// the coefficients of the polynomial F are identical in every evaluation (what the
// Baum-Eagon guarantee needs); its relative error against exp is below 1e-6. Sums are
// accumulated in double in a fixed order, so results do not depend on the number of
// threads.
#ifndef CMAPS_SYNC_INTERNAL_NEIGHBOR_OBJECTIVE_H_
#define CMAPS_SYNC_INTERNAL_NEIGHBOR_OBJECTIVE_H_

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <vector>

#include "cmaps/shape/knn_graph.h"

namespace cmaps::sync_internal {

// exp(-q) for q >= 0, relative error below 1e-6 for q <= 87, where q is clamped
// (exp(-87) ~ 1.6e-38; a NaN q also gives that). Cephes' expf scheme: -q = k ln 2 + r
// with |r| <= ln 2 / 2, a degree-7 polynomial for exp(r), 2^k from the exponent bits.
// No branches or calls (the clamp compares the bit patterns as integers, which orders
// non-negative floats), so loops over it vectorise with plain SSE2, and no fused
// multiply-add contraction changes its value between call sites (ISO C++ mode).
inline float KernelExpNeg(float q) {
  const int32_t bits = std::bit_cast<int32_t>(q);
  constexpr int32_t kLimit = std::bit_cast<int32_t>(87.0f);
  const float y = -std::bit_cast<float>(bits < kLimit ? bits : kLimit);
  // round(y / ln 2) by the 1.5 * 2^23 trick (exact for |y / ln 2| < 2^22).
  const float k = (y * 1.44269504088896341f + 12582912.0f) - 12582912.0f;
  const float r = (y - k * 0.693359375f) - k * -2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * r * r + r + 1.0f;
  const int32_t exponent = (static_cast<int32_t>(k) + 127) << 23;  // k in [-126, 0]
  return p * std::bit_cast<float>(exponent);
}

// Rows of a non-negative sparse matrix: row s holds ids[offsets[s] .. offsets[s+1])
// (target samples, increasing) with values in the same positions.
struct SparseRows {
  std::vector<int64_t> offsets{0};
  std::vector<int> ids;
  std::vector<double> values;

  int num_rows() const { return static_cast<int>(offsets.size()) - 1; }
  int64_t size(int s) const { return offsets[s + 1] - offsets[s]; }
};

// The source graph A_S as undirected edges {s, s'} with s < s', grouped by s (edges
// offsets[s] .. offsets[s+1]), each with w(s,s') and d_S(s,s'); and for every sample
// the edges in which it is the larger end (incoming[incoming_offsets[s'] ..]).
struct SourceEdges {
  std::vector<int64_t> offsets{0};
  std::vector<int> lower;
  std::vector<int> upper;
  std::vector<double> weight;
  std::vector<float> distance;
  std::vector<int64_t> incoming_offsets{0};
  std::vector<int64_t> incoming;
};

// `distances` is the source's M x M matrix; `knn` its kNN graph over the same M.
SourceEdges BuildSourceEdges(const KnnGraph& knn, const Eigen::MatrixXf& distances);

// Returns F over `rows` and, when `gradient` is not null, fills it with dF/dC at every
// stored entry (same layout as rows.values). `target_distances` is M_T x M_T. Entries
// with value 0 contribute nothing and may be present. Parallel over rows with
// `num_threads` OpenMP threads (0: default); the result does not depend on it.
double EvaluateNeighborObjective(const SparseRows& rows, const SourceEdges& edges,
                                 const Eigen::MatrixXf& target_distances, double sigma,
                                 int num_threads, std::vector<double>* gradient);

}  // namespace cmaps::sync_internal

#endif  // CMAPS_SYNC_INTERNAL_NEIGHBOR_OBJECTIVE_H_
