// Functional maps between two shapes (Ovsjanikov et al. 2012) in the convention of
// cmaps: for a point map T: S -> T with pull-back matrix Pi (#V_S by #V_T, row s has
// its 1 at T(s)), the functional map is P = Phi_S^+ Pi Phi_T, k_S by k_T, taking the
// coefficients of a function on T to those of its pull-back on S, so that
// Phi_S P ~ Pi Phi_T and, P being close to orthogonal for near-isometries,
// T(s) = argmin_t |Phi_S(s) - Phi_T(t) P^T| (the adjoint form; see the .cc).
//
// Initial map (FitFunctionalMap): the least-squares minimiser of
//   w_d |P A_T - A_S|^2                        descriptor preservation
// + w_l sum_ij P_ij^2 (lambda_T,j - lambda_S,i)^2   commutativity with the Laplacian
// + w_c sum_d |P D_T,d - D_S,d P|^2            descriptor commutativity (Nogneng &
//                                               Ovsjanikov 2017)
// + w_o sum_d |P O_T,d - s O_S,d P|^2          orientation (Ren et al. 2018): s = +1
//                                               favours orientation-preserving maps
// + w_m |P H_T - H_S|^2                        landmarks, when given: H's columns
//                                               are the coefficients of heat kernels
//                                               at corresponding vertices (below)
// a linear system in the k_S k_T entries of P, solved directly (each term's normal
// matrix is a sum of Kronecker products). Each term is scaled by the mean diagonal
// of its normal matrix, so the weights are relative and scale-free.
//
// Refinement (ZoomOut, Melzi et al. 2019): alternately recover the point map by
// nearest neighbours in the spectral embedding and re-fit P in a basis a few functions
// larger, on the ZoomOut points of both shapes (shape_spectrum.h).
//
// ZoomOut, NearestRows and PointMapFromFunctionalMap below are the double-precision
// reference. The matcher and dense maps run the same steps in single precision with a
// blocked nearest-neighbour kernel (initial/internal/spectral_zoomout.h), 4-6x faster;
// the tests compare the two.
#ifndef CMAPS_INITIAL_FUNCTIONAL_MAP_H_
#define CMAPS_INITIAL_FUNCTIONAL_MAP_H_

#include <Eigen/Core>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/shape_spectrum.h"

namespace cmaps {

struct FunctionalMapOptions {
  int basis_size = 30;                 // k of the initial map (<= operator_size)
  double descriptor_weight = 1.0;      // w_d
  double laplacian_weight = 1.0;       // w_l
  double commutativity_weight = 1.0;   // w_c
  double orientation_weight = 1.0;     // w_o (0: plain functional map)
  bool orientation_reversing = false;  // s = -1: look for the mirror map instead
  double landmark_weight = 1.0;        // w_m (used only with landmarks)
  absl::Status Validate() const;
};

// Corresponding vertices (local ids of the two main components), e.g. the user's
// keypoint matches. Each pair gives descriptors that only it can give: the heat kernels
// k_t(s, .) and k_t(t, .), whose coefficients in an M-orthonormal basis are
// exp(-lambda_i t) phi_i(s) (no mesh-level solve), at two times t = 1 / lambda_k and
// 4 / lambda_k (lambda_k the largest eigenvalue of the fitted basis, the mean of the
// two shapes'), each column scaled to unit norm so that every landmark counts the same.
struct LandmarkPairs {
  std::vector<int> source;
  std::vector<int> target;  // same size

  bool empty() const { return source.empty(); }
};

// k by k, with k = min(basis_size, both operator sizes). Fails on bad options, when
// the two spectra have different descriptor counts, or on a landmark out of range.
absl::StatusOr<Eigen::MatrixXd> FitFunctionalMap(const ShapeSpectrum& source,
                                                 const ShapeSpectrum& target,
                                                 const FunctionalMapOptions& options,
                                                 const LandmarkPairs& landmarks = {});

struct ZoomOutOptions {
  int final_size = 100;  // k at the end (clamped to both bases)
  int step = 5;          // basis functions added per iteration
  absl::Status Validate() const;
};

// Nearest neighbours: for every row q of `queries` (m by k), the row of `points` (n by
// k) closest in Euclidean distance. Returns m indices into `points`.
std::vector<int> NearestRows(const Eigen::MatrixXd& queries,
                             const Eigen::MatrixXd& points);

// Point map from P (k_S by k_T): for each local source vertex in `source_vertices`,
// the local target vertex t among `target_vertices` minimising |Phi_S(s) - Phi_T(t) P^T|.
std::vector<int> PointMapFromFunctionalMap(const ShapeSpectrum& source,
                                           const ShapeSpectrum& target,
                                           const Eigen::MatrixXd& p,
                                           std::span<const int> source_vertices,
                                           std::span<const int> target_vertices);

// Least-squares P (k by k) from correspondences source_vertices[r] ->
// target_vertices[r] (local ids): argmin sum_r |Phi_S(s_r) P - Phi_T(t_r)|^2.
Eigen::MatrixXd FitFromCorrespondences(const ShapeSpectrum& source,
                                       const ShapeSpectrum& target, int k,
                                       std::span<const int> source_vertices,
                                       std::span<const int> target_vertices);

// ZoomOut from `initial` (square) to options.final_size on the ZoomOut points;
// returns the final P.
absl::StatusOr<Eigen::MatrixXd> ZoomOut(const ShapeSpectrum& source,
                                        const ShapeSpectrum& target,
                                        const Eigen::MatrixXd& initial,
                                        const ZoomOutOptions& options);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_FUNCTIONAL_MAP_H_
