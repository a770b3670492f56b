// Brute-force nearest neighbours in a spectral embedding, the inner loop of ZoomOut and
// of dense vertex maps (dense_map.h): for every query row, the point row at the
// smallest Euclidean distance, as argmin_t |y_t|^2 - 2 <q, y_t> in single precision.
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
#include <vector>

namespace cmaps::internal {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// For every row of `queries` (m by k), the index of the nearest row of `points` (n by
// k, same k). Returns m indices in [0, n), or all -1 when n == 0. `num_threads` > 1
// splits the queries between OpenMP threads (the result does not depend on it).
std::vector<int> NearestRowsFloat(const RowMatrixXf& queries, const RowMatrixXf& points,
                                  int num_threads = 1);

}  // namespace cmaps::internal

#endif  // CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_H_
