// Single-precision ZoomOut (see spectral_zoomout.h).
#include "initial/internal/spectral_zoomout.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace cmaps::internal {

Eigen::MatrixXd SolveNormalEquations(Eigen::MatrixXd gram, const Eigen::MatrixXd& xty) {
  const Eigen::Index k = gram.rows();
  gram.diagonal().array() += 1e-8 * gram.trace() / static_cast<double>(k);
  return Eigen::LDLT<Eigen::MatrixXd>(gram).solve(xty);
}

std::vector<int> NearestMappedRows(const RowMatrixXf& queries, const RowMatrixXf& points,
                                   const Eigen::MatrixXd& p, int num_threads,
                                   bool pruned) {
  const RowMatrixXf mapped = points.leftCols(p.cols()) * p.transpose().cast<float>();
  const auto search = [&](const RowMatrixXf& q) {
    return pruned ? NearestRowsPruned(q, mapped, num_threads)
                  : NearestRowsFloat(q, mapped, num_threads);
  };
  // Whole rows are searched as they are; wider ones are cut to k_S columns first.
  if (queries.cols() == p.rows()) return search(queries);
  return search(queries.leftCols(p.rows()));
}

Eigen::MatrixXd ZoomOutOnRows(const RowMatrixXf& source_rows,
                              const RowMatrixXf& target_rows, const Eigen::MatrixXd& p,
                              int final_size, int step, int num_threads,
                              std::span<const std::pair<int, int>> fixed) {
  int k = static_cast<int>(std::min(p.rows(), p.cols()));
  Eigen::MatrixXd out = p.topLeftCorner(k, k);
  if (k >= final_size || source_rows.rows() == 0 || target_rows.rows() == 0) return out;
  // The source points never change: their Gram matrix once, its leading block per size.
  const Eigen::MatrixXd xd = source_rows.leftCols(final_size).cast<double>();
  const Eigen::MatrixXd gram = xd.transpose() * xd;
  RowMatrixXf y(source_rows.rows(), final_size);  // the images' rows
  while (k < final_size) {
    std::vector<int> images =
        NearestMappedRows(source_rows, target_rows, out, num_threads, false);
    for (const auto& [source, target] : fixed) images[source] = target;
    k = std::min(final_size, k + step);
    for (size_t r = 0; r < images.size(); ++r) {
      y.row(r).head(k) = target_rows.row(images[r]).head(k);
    }
    const Eigen::MatrixXf xty = source_rows.leftCols(k).transpose() * y.leftCols(k);
    out = SolveNormalEquations(gram.topLeftCorner(k, k), xty.cast<double>());
  }
  return out;
}

}  // namespace cmaps::internal
