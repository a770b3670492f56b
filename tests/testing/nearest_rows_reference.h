// Random point rows and the brute-force double-precision nearest row that the
// nearest-neighbour kernels (initial/internal/nearest_rows.h) are checked against.
#ifndef CMAPS_TESTS_TESTING_NEAREST_ROWS_REFERENCE_H_
#define CMAPS_TESTS_TESTING_NEAREST_ROWS_REFERENCE_H_

#include <random>

#include "initial/internal/nearest_rows.h"

namespace cmaps::test {

using internal::RowMatrixXf;

// rows x cols standard normal values.
inline RowMatrixXf RandomRows(int rows, int cols, std::mt19937& random) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  RowMatrixXf m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = normal(random);
  }
  return m;
}

// Squared distance of row i of a and row j of b in double, computed directly (no
// expansion).
inline double RowDistance(const RowMatrixXf& a, int i, const RowMatrixXf& b, int j) {
  return (a.row(i).cast<double>() - b.row(j).cast<double>()).squaredNorm();
}

// The first row of `points` (at least one) nearest to row q of `queries`.
inline int BruteForceNearest(const RowMatrixXf& queries, int q,
                             const RowMatrixXf& points) {
  int best = 0;
  double best_distance = RowDistance(queries, q, points, 0);
  for (int t = 1; t < points.rows(); ++t) {
    const double d = RowDistance(queries, q, points, t);
    if (d < best_distance) best_distance = d, best = t;
  }
  return best;
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_NEAREST_ROWS_REFERENCE_H_
