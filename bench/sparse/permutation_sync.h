// Reference implementations of two classic permutation-synchronisation methods, for
// issue 13's comparison (bench only, not the product; the product's own step is
// cmaps/sync/sparse_initial_maps.h). Both take partial keypoint maps between n shapes
// with K keypoints each and return, for every shape, a bijection of its keypoints onto
// a universe of K points (the keypoints of shape 0), hence cycle-consistent maps
// between every ordered pair.
//
// Spectral (Pachauri, Kondor and Singh 2013, "Solving the multi-way matching problem
// by permutation synchronization"): the nK x nK symmetric matrix T has identity
// diagonal blocks and, for every given map i -> j, a 1 at (i:k, j:image[k]) and its
// transpose (a pair given in both directions adds both); U are its K leading
// eigenvectors (Spectra, Lanczos), and shape i's bijection is the permutation nearest to
// the K x K block U_i U_0^T (Hungarian method, maximising the trace).
//
// Projected power method (Chen and Candes 2018, "The projected power method: an
// efficient algorithm for joint alignment from pairwise differences", on
// permutations): from the spectral solution, every shape's bijection X_i is replaced by
// the permutation nearest to sum_j T_ij X_j (all shapes at once), until nothing changes
// or max_iterations.
#ifndef CMAPS_BENCH_SPARSE_PERMUTATION_SYNC_H_
#define CMAPS_BENCH_SPARSE_PERMUTATION_SYNC_H_

#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "sparse/keypoint_maps.h"

namespace cmaps::bench {

struct PermutationSync {
  // [i][k]: the universe point of keypoint k of shape i; every row is a permutation.
  std::vector<std::vector<int>> to_universe;
  int iterations = 0;  // projected power steps taken (0 for the spectral method)
  double seconds = 0.0;
};

// The assignment maximising sum_k score(k, assignment[k]) over permutations of a
// square matrix (Hungarian method with potentials, O(K^3)).
std::vector<int> MaxAssignment(const Eigen::MatrixXd& score);

// Fails (InvalidArgument) on n < 2, K < 1, or a map with a shape or keypoint out of
// range.
absl::StatusOr<PermutationSync> SpectralSynchronization(
    int num_shapes, int num_keypoints, std::span<const KeypointMap> maps);

absl::StatusOr<PermutationSync> ProjectedPowerSynchronization(
    int num_shapes, int num_keypoints, std::span<const KeypointMap> maps,
    int max_iterations = 50);

// The maps i -> j (i != j) that `sync` implies, every ordered pair.
std::vector<KeypointMap> AllPairMaps(const PermutationSync& sync);

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_SPARSE_PERMUTATION_SYNC_H_
