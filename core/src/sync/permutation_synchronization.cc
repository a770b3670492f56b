// Spectral permutation synchronisation of partial sample maps; see the header.
#include "cmaps/sync/permutation_synchronization.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "Eigen/Core"
#include "Eigen/SparseCore"
#include "Spectra/MatOp/SparseSymMatProd.h"
#include "Spectra/SymEigsSolver.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

// The active samples of every shape and their rows in T.
struct ActiveSamples {
  std::vector<std::vector<int>> row_of;   // [i][s]: row of T, -1 when inactive
  std::vector<std::vector<int>> samples;  // [i]: active samples, by row
  int count = 0;                          // N
};

ActiveSamples FindActive(const ModelGraph& graph,
                         const std::vector<int>& samples_per_shape) {
  ActiveSamples active;
  const int n = graph.num_shapes();
  std::vector<std::vector<char>> used(n);
  for (int i = 0; i < n; ++i) used[i].assign(samples_per_shape[i], 0);
  for (const InitialMap& map : graph.maps()) {
    for (size_t s = 0; s < map.map.size(); ++s) {
      if (map.map[s] == kUnmapped) continue;
      used[map.source][s] = 1;
      used[map.target][map.map[s]] = 1;
    }
  }
  active.row_of.resize(n);
  active.samples.resize(n);
  for (int i = 0; i < n; ++i) {
    active.row_of[i].assign(samples_per_shape[i], -1);
    for (int s = 0; s < samples_per_shape[i]; ++s) {
      if (!used[i][s]) continue;
      active.row_of[i][s] = active.count++;
      active.samples[i].push_back(s);
    }
  }
  return active;
}

// Over the maps with at least one row (an empty map is a pair to read back only).
int MedianMappedRows(const ModelGraph& graph) {
  std::vector<int> rows;
  for (const InitialMap& map : graph.maps()) {
    const int mapped = static_cast<int>(std::count_if(
        map.map.begin(), map.map.end(), [](int t) { return t != kUnmapped; }));
    if (mapped > 0) rows.push_back(mapped);
  }
  if (rows.empty()) return 0;
  std::nth_element(rows.begin(), rows.begin() + rows.size() / 2, rows.end());
  return rows[rows.size() / 2];
}

Eigen::SparseMatrix<double> SyncMatrix(const ModelGraph& graph,
                                       const ActiveSamples& active,
                                       const std::vector<std::vector<double>>& weights) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int r = 0; r < active.count; ++r) entries.emplace_back(r, r, 1.0);
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    const InitialMap& map = graph.maps()[m];
    for (size_t s = 0; s < map.map.size(); ++s) {
      if (map.map[s] == kUnmapped) continue;
      const double w = weights[m].empty() ? 1.0 : weights[m][s];
      if (!(w > 0.0)) continue;
      const int a = active.row_of[map.source][s];
      const int b = active.row_of[map.target][map.map[s]];
      entries.emplace_back(a, b, w);
      entries.emplace_back(b, a, w);
    }
  }
  Eigen::SparseMatrix<double> t(active.count, active.count);
  t.setFromTriplets(entries.begin(), entries.end());
  t.makeCompressed();
  return t;
}

// The d leading eigenvectors of T, every row scaled to unit length (zero rows stay 0).
absl::StatusOr<Eigen::MatrixXd> UniverseCoordinates(const Eigen::SparseMatrix<double>& t,
                                                    int d) {
  const int n = static_cast<int>(t.rows());
  Spectra::SparseSymMatProd<double> op(t);
  const int ncv = std::min(n, 2 * d + 1);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, d, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-6);
  if (eigs.info() != Spectra::CompInfo::Successful) {
    return absl::InternalError("permutation synchronisation: no eigenvector convergence");
  }
  Eigen::MatrixXd u = eigs.eigenvectors();
  for (int r = 0; r < n; ++r) {
    const double norm = u.row(r).norm();
    if (norm > 0.0) u.row(r) /= norm;
  }
  return u;
}

// Mutual best matches between the active samples of the map's two shapes.
SynchronizedMap ReadBack(const InitialMap& map, int source_samples,
                         const ActiveSamples& active, const Eigen::MatrixXd& u,
                         double min_cosine) {
  SynchronizedMap out{map.source, map.target, PointMap(source_samples, kUnmapped),
                      std::vector<double>(source_samples, 0.0)};
  const std::vector<int>& from = active.samples[map.source];
  const std::vector<int>& to = active.samples[map.target];
  if (from.empty() || to.empty()) return out;
  Eigen::MatrixXd a(from.size(), u.cols()), b(to.size(), u.cols());
  for (size_t r = 0; r < from.size(); ++r)
    a.row(r) = u.row(active.row_of[map.source][from[r]]);
  for (size_t r = 0; r < to.size(); ++r)
    b.row(r) = u.row(active.row_of[map.target][to[r]]);
  const Eigen::MatrixXd cosine = a * b.transpose();
  std::vector<Eigen::Index> best_to(from.size()), best_from(to.size());
  for (Eigen::Index r = 0; r < cosine.rows(); ++r) cosine.row(r).maxCoeff(&best_to[r]);
  for (Eigen::Index c = 0; c < cosine.cols(); ++c) cosine.col(c).maxCoeff(&best_from[c]);
  for (Eigen::Index r = 0; r < cosine.rows(); ++r) {
    const Eigen::Index c = best_to[r];
    if (best_from[c] != r || !(cosine(r, c) >= min_cosine)) continue;
    out.image[from[r]] = to[c];
    out.confidence[from[r]] = cosine(r, c);
  }
  return out;
}

}  // namespace

absl::Status PermutationSyncOptions::Validate() const {
  if (universe_size < 0) return absl::InvalidArgumentError("universe_size must be >= 0");
  if (!(min_cosine >= -1.0 && min_cosine <= 1.0)) {
    return absl::InvalidArgumentError("min_cosine must be in [-1, 1]");
  }
  if (num_threads < 0) return absl::InvalidArgumentError("num_threads must be >= 0");
  return absl::OkStatus();
}

std::string PermutationSyncSummary::BriefReport() const {
  return absl::StrFormat(
      "permutation sync: %d active samples, universe %d, %d input rows -> %d rows "
      "(%d changed or dropped), %.2f s",
      active_samples, universe_size, input_rows, output_rows, changed_rows, seconds);
}

absl::StatusOr<std::vector<SynchronizedMap>> SynchronizePartialMaps(
    const ModelGraph& graph, const std::vector<int>& samples_per_shape,
    const std::vector<std::vector<double>>& weights,
    const PermutationSyncOptions& options, PermutationSyncSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(samples_per_shape.size()) != graph.num_shapes() ||
      weights.size() != graph.maps().size()) {
    return absl::InvalidArgumentError("shapes or weights do not fit the graph");
  }
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    const InitialMap& map = graph.maps()[m];
    if (static_cast<int>(map.map.size()) != samples_per_shape[map.source] ||
        (!weights[m].empty() && weights[m].size() != map.map.size())) {
      return absl::InvalidArgumentError(
          absl::StrCat("map ", map.source, " -> ", map.target, " does not fit"));
    }
    for (const int t : map.map) {
      if (t != kUnmapped && (t < 0 || t >= samples_per_shape[map.target])) {
        return absl::InvalidArgumentError("image out of range");
      }
    }
  }
  if (graph.maps().empty()) {
    return absl::FailedPreconditionError("no initial map to synchronise");
  }
  const ActiveSamples active = FindActive(graph, samples_per_shape);
  const int median = MedianMappedRows(graph);
  int d = options.universe_size > 0 ? options.universe_size : median;
  d = std::min(d, active.count - 1);
  if (d < 1)
    return absl::FailedPreconditionError("too few correspondences to synchronise");
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd u,
                         UniverseCoordinates(SyncMatrix(graph, active, weights), d));

  const int count = static_cast<int>(graph.maps().size());
  std::vector<SynchronizedMap> out(count);
  const int threads =
      options.num_threads > 0 ? options.num_threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int m = 0; m < count; ++m) {
    const InitialMap& map = graph.maps()[m];
    out[m] = ReadBack(map, samples_per_shape[map.source], active, u, options.min_cosine);
  }
  PermutationSyncSummary local;
  PermutationSyncSummary& s = summary != nullptr ? *summary : local;
  s = PermutationSyncSummary();
  s.active_samples = active.count;
  s.universe_size = d;
  for (int m = 0; m < count; ++m) {
    const PointMap& in = graph.maps()[m].map;
    for (size_t r = 0; r < in.size(); ++r) {
      s.input_rows += in[r] != kUnmapped;
      s.output_rows += out[m].image[r] != kUnmapped;
      s.changed_rows += in[r] != kUnmapped && out[m].image[r] != in[r];
    }
  }
  s.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace cmaps
