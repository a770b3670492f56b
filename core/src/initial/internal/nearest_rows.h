// Nearest neighbours in a spectral embedding, the inner loop of ZoomOut and of dense
// vertex maps (dense_map.h): for every query row, the point row at the smallest
// Euclidean distance, as argmin_t |y_t|^2 - 2 <q, y_t> in single precision. Two
// searches with the same answer: brute force (NearestRowsFloat) and one that skips
// points by cluster bounds (NearestRowsPruned, pruned_nearest_rows.cc).
//
// A register-blocked kernel (4 queries by 2 vectors of points, the points packed in
// panels so that one dimension of a panel is one contiguous load) that keeps only the
// running minimum of each query, never the m by n score matrix. It is compiled in three
// versions, chosen once at run time by the CPU: AVX-512 (16 floats per instruction),
// AVX2 + FMA (8) and the baseline x86-64 (SSE2) that shipped builds target, so no
// -march flag is needed. The versions round differently (fused multiply-adds), so an
// image can differ between machines where two points are at equal distance up to float
// rounding (relative 1e-6); on one machine the result is deterministic and does not
// depend on the number of threads.
#ifndef CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_H_
#define CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace cmaps::internal {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// For every row of `queries` (m by k), the index of the nearest row of `points` (n by
// k, same k). Returns m indices in [0, n), or all -1 when n == 0. `num_threads` > 1
// splits the queries between OpenMP threads (the result does not depend on it).
std::vector<int> NearestRowsFloat(const RowMatrixXf& queries, const RowMatrixXf& points,
                                  int num_threads = 1);

// How much of the brute-force work a pruned search did (for measurements).
struct PrunedSearchStats {
  int64_t clusters = 0;         // clusters of points
  int64_t pairs = 0;            // (group of 4 queries, cluster) pairs: brute force
  int64_t pairs_evaluated = 0;  // of which distances were computed in part
  int64_t panels_finished = 0;  // panels of points whose distances were completed
};

// The same answer as NearestRowsFloat (same scores, same first-index rule), with less
// work where the points lie near a low-dimensional set, as a surface does in a spectral
// embedding. Every dimension of that embedding carries about the same energy (an
// M-orthonormal basis), so no prefix of dimensions is a good proxy for the distance;
// but the leading (low-frequency) dimensions vary slowly along the surface, which makes
// clusters of neighbouring points small there:
// - the points are split into clusters of 32 (recursive halving at the median along a
//   far-apart pair, in the first 12 dimensions), each with a centre and a radius there;
//   the queries into groups of 4 near each other, the same way;
// - a group computes its distances to every centre (12 dimensions), evaluates first
//   the clusters of the previous group's answers and of its nearest centres, then
//   every other cluster whose bound |q - c| - r (a distance in 12 of the dimensions,
//   so a lower bound of the full one) does not exceed a query's best distance so far;
// - in a cluster, each panel's distances are checked after 12, 24 and 48 dimensions
//   (a partial sum of squares never exceeds the whole) and finished only if some
//   point may still beat some query's best.
// Every bound carries a margin for float rounding (the scores' error is below
// (k + 3) u (|q| + |y|)^2), so a skipped point never has a float score that would win
// or tie. Inputs with non-finite values or values above 1e15, or at most 32 points, go
// to NearestRowsFloat itself. Extra cost: O(n k log n) for the clusters. The pruning
// rate is in `stats`; docs/RESULTS.md has it for the dense maps.
std::vector<int> NearestRowsPruned(const RowMatrixXf& queries, const RowMatrixXf& points,
                                   int num_threads = 1,
                                   PrunedSearchStats* stats = nullptr);

}  // namespace cmaps::internal

#endif  // CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_H_
