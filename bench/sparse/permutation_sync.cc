#include "sparse/permutation_sync.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "Eigen/SparseCore"
#include "Spectra/MatOp/SparseSymMatProd.h"
#include "Spectra/SymEigsSolver.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps::bench {
namespace {

using Clock = std::chrono::steady_clock;

absl::Status ValidateMaps(int n, int k_count, std::span<const KeypointMap> maps) {
  if (n < 2 || k_count < 1) {
    return absl::InvalidArgumentError("need >= 2 shapes and >= 1 keypoint");
  }
  for (const KeypointMap& map : maps) {
    if (map.source < 0 || map.source >= n || map.target < 0 || map.target >= n ||
        map.source == map.target || static_cast<int>(map.image.size()) != k_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("map ", map.source, " -> ", map.target, " does not fit"));
    }
    for (const int t : map.image) {
      if (t < -1 || t >= k_count) {
        return absl::InvalidArgumentError("keypoint out of range");
      }
    }
  }
  return absl::OkStatus();
}

// T of the header, without its identity diagonal blocks (added by the callers that
// need them).
Eigen::SparseMatrix<double> PairwiseMatrix(int n, int k_count,
                                           std::span<const KeypointMap> maps) {
  std::vector<Eigen::Triplet<double>> entries;
  for (const KeypointMap& map : maps) {
    for (int k = 0; k < k_count; ++k) {
      if (map.image[k] < 0) continue;
      const int row = map.source * k_count + k;
      const int col = map.target * k_count + map.image[k];
      entries.emplace_back(row, col, 1.0);
      entries.emplace_back(col, row, 1.0);
    }
  }
  Eigen::SparseMatrix<double> t(n * k_count, n * k_count);
  t.setFromTriplets(entries.begin(), entries.end());
  return t;
}

// Spectral bijections from T's K leading eigenvectors.
absl::StatusOr<std::vector<std::vector<int>>> SpectralBijections(
    const Eigen::SparseMatrix<double>& pairwise, int n, int k_count) {
  Eigen::SparseMatrix<double> t = pairwise;
  for (int r = 0; r < n * k_count; ++r) t.coeffRef(r, r) += 1.0;
  t.makeCompressed();
  Spectra::SparseSymMatProd<double> op(t);
  const int ncv = std::min(n * k_count, 2 * k_count + 1);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, k_count, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-8);
  if (eigs.info() != Spectra::CompInfo::Successful) {
    return absl::InternalError("the eigensolver did not converge");
  }
  const Eigen::MatrixXd u = eigs.eigenvectors();
  const Eigen::MatrixXd u0 = u.topRows(k_count);
  std::vector<std::vector<int>> to_universe(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::MatrixXd score = u.middleRows(i * k_count, k_count) * u0.transpose();
    to_universe[i] = MaxAssignment(score);
  }
  return to_universe;
}

}  // namespace

std::vector<int> MaxAssignment(const Eigen::MatrixXd& score) {
  // Minimum-cost assignment of cost = -score, rows 1..K to columns 1..K, with row
  // potentials u and column potentials v; p[c] is the row assigned to column c.
  const int k = static_cast<int>(score.rows());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(k + 1, 0.0), v(k + 1, 0.0);
  std::vector<int> p(k + 1, 0), way(k + 1, 0);
  for (int row = 1; row <= k; ++row) {
    p[0] = row;
    int column = 0;
    std::vector<double> min_reduced(k + 1, inf);
    std::vector<char> used(k + 1, 0);
    do {
      used[column] = 1;
      const int r = p[column];
      double delta = inf;
      int next = 0;
      for (int c = 1; c <= k; ++c) {
        if (used[c]) continue;
        const double reduced = -score(r - 1, c - 1) - u[r] - v[c];
        if (reduced < min_reduced[c]) {
          min_reduced[c] = reduced;
          way[c] = column;
        }
        if (min_reduced[c] < delta) {
          delta = min_reduced[c];
          next = c;
        }
      }
      for (int c = 0; c <= k; ++c) {
        if (used[c]) {
          u[p[c]] += delta;
          v[c] -= delta;
        } else {
          min_reduced[c] -= delta;
        }
      }
      column = next;
    } while (p[column] != 0);
    do {  // augment along the alternating path
      const int previous = way[column];
      p[column] = p[previous];
      column = previous;
    } while (column != 0);
  }
  std::vector<int> assignment(k, -1);
  for (int c = 1; c <= k; ++c) assignment[p[c] - 1] = c - 1;
  return assignment;
}

absl::StatusOr<PermutationSync> SpectralSynchronization(
    int num_shapes, int num_keypoints, std::span<const KeypointMap> maps) {
  const Clock::time_point start = Clock::now();
  CMAPS_RETURN_IF_ERROR(ValidateMaps(num_shapes, num_keypoints, maps));
  PermutationSync sync;
  CMAPS_ASSIGN_OR_RETURN(
      sync.to_universe,
      SpectralBijections(PairwiseMatrix(num_shapes, num_keypoints, maps), num_shapes,
                         num_keypoints));
  sync.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sync;
}

absl::StatusOr<PermutationSync> ProjectedPowerSynchronization(
    int num_shapes, int num_keypoints, std::span<const KeypointMap> maps,
    int max_iterations) {
  const Clock::time_point start = Clock::now();
  CMAPS_RETURN_IF_ERROR(ValidateMaps(num_shapes, num_keypoints, maps));
  const int n = num_shapes, k_count = num_keypoints;
  const Eigen::SparseMatrix<double> pairwise = PairwiseMatrix(n, k_count, maps);
  PermutationSync sync;
  CMAPS_ASSIGN_OR_RETURN(sync.to_universe, SpectralBijections(pairwise, n, k_count));
  // Row-major T: row (i, k) lists the (j, l) matched to keypoint k of i.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = pairwise;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    std::vector<std::vector<int>> next(n);
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      // sum_j T_ij X_j (j = i included): keypoint k of i votes for the universe point
      // of every keypoint it is matched to, and for its own.
      Eigen::MatrixXd votes = Eigen::MatrixXd::Zero(k_count, k_count);
      for (int k = 0; k < k_count; ++k) {
        votes(k, sync.to_universe[i][k]) += 1.0;  // T_ii = I
        const int r = i * k_count + k;
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, r); it;
             ++it) {
          const int j = static_cast<int>(it.col()) / k_count;
          const int l = static_cast<int>(it.col()) % k_count;
          votes(k, sync.to_universe[j][l]) += it.value();
        }
      }
      next[i] = MaxAssignment(votes);
      changed = changed || next[i] != sync.to_universe[i];
    }
    sync.to_universe = std::move(next);
    sync.iterations = iteration + 1;
    if (!changed) break;
  }
  sync.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sync;
}

std::vector<KeypointMap> AllPairMaps(const PermutationSync& sync) {
  const int n = static_cast<int>(sync.to_universe.size());
  std::vector<KeypointMap> maps;
  for (int j = 0; j < n; ++j) {
    const int k_count = static_cast<int>(sync.to_universe[j].size());
    std::vector<int> from_universe(k_count, -1);
    for (int k = 0; k < k_count; ++k) from_universe[sync.to_universe[j][k]] = k;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      KeypointMap map{i, j, std::vector<int>(k_count, -1)};
      for (int k = 0; k < k_count; ++k) {
        map.image[k] = from_universe[sync.to_universe[i][k]];
      }
      maps.push_back(std::move(map));
    }
  }
  std::sort(maps.begin(), maps.end(), [](const KeypointMap& a, const KeypointMap& b) {
    return a.source != b.source ? a.source < b.source : a.target < b.target;
  });
  return maps;
}

}  // namespace cmaps::bench
