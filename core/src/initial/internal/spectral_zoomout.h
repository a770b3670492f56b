// ZoomOut (Melzi et al. 2019; functional_map.h) in single precision on the basis rows of
// the ZoomOut points, shared by the pairwise matcher and dense vertex maps: the point
// maps come from the float nearest-neighbour kernel (nearest_rows.h), the fits are
// least squares in double from a Gram matrix of the source rows computed once.
// functional_map.h's double-precision ZoomOut is the reference it is tested against.
#ifndef CMAPS_INITIAL_INTERNAL_SPECTRAL_ZOOMOUT_H_
#define CMAPS_INITIAL_INTERNAL_SPECTRAL_ZOOMOUT_H_

#include <Eigen/Core>
#include <span>
#include <utility>
#include <vector>

#include "initial/internal/nearest_rows.h"

namespace cmaps::internal {

// Rows `ids` of `basis` (any scalar type), their first k columns, in float.
template <typename Basis>
RowMatrixXf BasisRows(const Basis& basis, std::span<const int> ids, int k) {
  RowMatrixXf out(static_cast<Eigen::Index>(ids.size()), k);
  for (size_t r = 0; r < ids.size(); ++r) {
    out.row(r) = basis.row(ids[r]).head(k).template cast<float>();
  }
  return out;
}

// argmin_P |X P - Y|^2 from the normal equations X^T X P = X^T Y, with the tiny ridge of
// FitFromCorrespondences (functional_map.h), relative to the Gram matrix's scale.
Eigen::MatrixXd SolveNormalEquations(Eigen::MatrixXd gram, const Eigen::MatrixXd& xty);

// For every row of `queries` (k_S columns used), the row t of `points` (k_T columns
// used) minimising |query - points_t P^T|: the adjoint form of
// PointMapFromFunctionalMap (functional_map.h). P is k_S by k_T. `pruned`: the exact
// pruned search (NearestRowsPruned), else brute force; the answers are the same.
std::vector<int> NearestMappedRows(const RowMatrixXf& queries, const RowMatrixXf& points,
                                   const Eigen::MatrixXd& p, int num_threads,
                                   bool pruned);

// ZoomOut from `p` (its leading square block is used) to `final_size`, `step` functions
// at a time, with brute-force searches (on ~1000 points the pruned one is no faster).
// `source_rows` / `target_rows`: the basis rows of the source's and the target's ZoomOut
// points, at least final_size columns each. `fixed`: pairs (source row, target row)
// whose image is given (landmarks): every iteration maps them so, instead of by the
// nearest neighbour, so that ZoomOut keeps to them as the initial map did. Returns the
// final P (p's square block unchanged when it is already final_size or larger).
Eigen::MatrixXd ZoomOutOnRows(const RowMatrixXf& source_rows,
                              const RowMatrixXf& target_rows, const Eigen::MatrixXd& p,
                              int final_size, int step, int num_threads,
                              std::span<const std::pair<int, int>> fixed = {});

}  // namespace cmaps::internal

#endif  // CMAPS_INITIAL_INTERNAL_SPECTRAL_ZOOMOUT_H_
