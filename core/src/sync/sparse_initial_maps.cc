// The sparse-initial-maps step before the soft maps; see the header.
#include "cmaps/sync/sparse_initial_maps.h"

#include <omp.h>

#include <algorithm>
#include <chrono>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/sync/correspondence_consistency.h"

namespace cmaps {
namespace {

double MedianCoverage(const ModelGraph& graph) {
  std::vector<double> coverage;
  for (const InitialMap& map : graph.maps()) {
    if (map.map.empty()) continue;
    const auto mapped = std::count_if(map.map.begin(), map.map.end(),
                                      [](int t) { return t != kUnmapped; });
    coverage.push_back(static_cast<double>(mapped) / static_cast<double>(map.map.size()));
  }
  if (coverage.empty()) return 1.0;
  std::nth_element(coverage.begin(), coverage.begin() + coverage.size() / 2,
                   coverage.end());
  return coverage[coverage.size() / 2];
}

// Step 1 for every map (empty vectors when switched off); weights below min_weight
// become 0.
absl::StatusOr<std::vector<std::vector<double>>> ConsistencyWeights(
    const ModelGraph& graph, std::span<const Shape> shapes, double sigma,
    const SparseMapsOptions& options) {
  const int count = static_cast<int>(graph.maps().size());
  std::vector<std::vector<double>> weights(count);
  if (!options.consistency_weights) return weights;
  std::vector<absl::Status> errors(count);
#pragma omp parallel for schedule(dynamic)
  for (int m = 0; m < count; ++m) {
    const InitialMap& map = graph.maps()[m];
    absl::StatusOr<std::vector<double>> w =
        CorrespondenceConsistency(map, shapes[map.source], shapes[map.target], sigma,
                                  options.consistency_iterations);
    if (!w.ok()) {
      errors[m] = w.status();
      continue;
    }
    weights[m] = *std::move(w);
    for (double& x : weights[m]) {
      if (x < options.min_weight) x = 0.0;
    }
  }
  for (const absl::Status& error : errors) CMAPS_RETURN_IF_ERROR(error);
  return weights;
}

// The anchors of every map: synchronised (step 2), or the input's rows that kept a
// weight.
absl::StatusOr<std::vector<SynchronizedMap>> Anchors(
    const ModelGraph& graph, const std::vector<int>& samples,
    const std::vector<std::vector<double>>& weights, const SparseMapsOptions& options,
    SparseMapsSummary& summary) {
  if (options.synchronize) {
    return SynchronizePartialMaps(graph, samples, weights, options.sync, &summary.sync);
  }
  std::vector<SynchronizedMap> anchors;
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    const InitialMap& map = graph.maps()[m];
    SynchronizedMap a{map.source, map.target, map.map,
                      std::vector<double>(map.map.size(), 1.0)};
    for (size_t s = 0; s < map.map.size(); ++s) {
      if (map.map[s] == kUnmapped) a.confidence[s] = 0.0;
      if (!weights[m].empty()) a.confidence[s] = weights[m][s];
      if (a.confidence[s] <= 0.0) a.image[s] = kUnmapped;
    }
    anchors.push_back(std::move(a));
  }
  return anchors;
}

// Up to complete_graph_max_shapes shapes: `initial` and an empty map (no
// correspondence, the median weight) for every ordered pair it lacks, which step 2
// then reads back; `weights` gets an empty entry for each. Otherwise `initial`.
ModelGraph PairsToRead(const ModelGraph& initial, const std::vector<int>& samples,
                       const SparseMapsOptions& options,
                       std::vector<std::vector<double>>& weights) {
  if (!options.synchronize || initial.num_shapes() > options.complete_graph_max_shapes) {
    return initial;
  }
  std::vector<double> given;
  for (const InitialMap& map : initial.maps()) given.push_back(map.weight);
  std::nth_element(given.begin(), given.begin() + given.size() / 2, given.end());
  const double median = given[given.size() / 2];
  ModelGraph all = initial;
  const int n = initial.num_shapes();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j || initial.Find(i, j) != nullptr) continue;
      // Cannot fail: the pair is new and the map fits its source.
      all.AddMap(InitialMap{i, j, median, PointMap(samples[i], kUnmapped)}, samples)
          .IgnoreError();
      weights.emplace_back();
    }
  }
  return all;
}

bool HasAnchor(const SynchronizedMap& map) {
  return std::any_of(map.image.begin(), map.image.end(),
                     [](int t) { return t != kUnmapped; });
}

}  // namespace

absl::Status SparseMapsOptions::Validate() const {
  if (!(sparse_coverage > 0.0 && sparse_coverage <= 1.0)) {
    return absl::InvalidArgumentError("sparse_coverage must be in (0, 1]");
  }
  if (consistency_iterations < 1) {
    return absl::InvalidArgumentError("consistency_iterations must be >= 1");
  }
  if (!(min_weight >= 0.0 && min_weight < 1.0)) {
    return absl::InvalidArgumentError("min_weight must be in [0, 1)");
  }
  if (complete_graph_max_shapes < 0) {
    return absl::InvalidArgumentError("complete_graph_max_shapes must be >= 0");
  }
  CMAPS_RETURN_IF_ERROR(sync.Validate());
  return extension.Validate();
}

std::string SparseMapsSummary::BriefReport() const {
  if (!applied) {
    return absl::StrFormat("sparse initial maps: not applied (median coverage %.2f)",
                           median_coverage);
  }
  return absl::StrFormat("sparse initial maps: median coverage %.2f; %s; %.2f s",
                         median_coverage, sync.BriefReport(), seconds);
}

absl::StatusOr<ModelGraph> PrepareSparseInitialMaps(const ModelGraph& initial,
                                                    std::span<const Shape> shapes,
                                                    double sigma,
                                                    const SparseMapsOptions& options,
                                                    SparseMapsSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  SparseMapsSummary local;
  SparseMapsSummary& out = summary != nullptr ? *summary : local;
  out = SparseMapsSummary();
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(shapes.size()) != initial.num_shapes()) {
    return absl::InvalidArgumentError("shapes do not fit the model graph");
  }
  out.median_coverage = MedianCoverage(initial);
  out.applied = options.mode == SparseMapsMode::kOn ||
                (options.mode == SparseMapsMode::kAuto &&
                 out.median_coverage < options.sparse_coverage);
  if (!out.applied || initial.maps().empty()) {
    out.applied = false;
    return initial;
  }
  const std::vector<int> samples = SampleCounts(shapes);
  CMAPS_ASSIGN_OR_RETURN(std::vector<std::vector<double>> weights,
                         ConsistencyWeights(initial, shapes, sigma, options));
  const ModelGraph pairs = PairsToRead(initial, samples, options, weights);
  CMAPS_ASSIGN_OR_RETURN(const std::vector<SynchronizedMap> anchors,
                         Anchors(pairs, samples, weights, options, out));

  // A map the synchronisation emptied falls back to its own rows; a pair added by
  // PairsToRead (after the given ones) has none and is left out.
  const int given = static_cast<int>(initial.maps().size());
  const auto left_out = [&](int m) { return m >= given && !HasAnchor(anchors[m]); };
  const int count = static_cast<int>(pairs.maps().size());
  std::vector<absl::StatusOr<PointMap>> extended(count, absl::UnknownError("not run"));
#pragma omp parallel for schedule(dynamic)
  for (int m = 0; m < count; ++m) {
    if (left_out(m)) continue;
    const InitialMap& map = pairs.maps()[m];
    const bool own = !HasAnchor(anchors[m]);
    extended[m] =
        ExtendFromAnchors(own ? map.map : anchors[m].image,
                          own ? std::vector<double>() : anchors[m].confidence,
                          shapes[map.source], shapes[map.target], options.extension);
  }
  ModelGraph prepared(initial.num_shapes());
  for (int m = 0; m < count; ++m) {
    if (left_out(m)) continue;
    const InitialMap& map = pairs.maps()[m];
    if (!extended[m].ok()) {
      return absl::Status(extended[m].status().code(),
                          absl::StrCat("extending map ", map.source, " -> ", map.target,
                                       ": ", extended[m].status().message()));
    }
    CMAPS_RETURN_IF_ERROR(prepared.AddMap(
        InitialMap{map.source, map.target, map.weight, *std::move(extended[m])},
        samples));
  }
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return prepared;
}

}  // namespace cmaps
