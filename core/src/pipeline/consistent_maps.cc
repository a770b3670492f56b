#include "cmaps/pipeline/consistent_maps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// |a - b| < tolerance |b|, with a zero previous value counting as stable only when the
// new one is zero too.
bool Stable(double current, double previous, double tolerance) {
  return std::abs(current - previous) <= tolerance * std::abs(previous);
}

double Score(const QualityReport& quality) {
  return quality.neighbor.mean + quality.cycle.mean;
}

}  // namespace

absl::Status ConsistentMapsOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(sparse.Validate());
  CMAPS_RETURN_IF_ERROR(pruning.Validate());
  CMAPS_RETURN_IF_ERROR(diffusion.Validate());
  CMAPS_RETURN_IF_ERROR(joint.Validate());
  CMAPS_RETURN_IF_ERROR(network.Validate());
  CMAPS_RETURN_IF_ERROR(quality.Validate());
  if (max_bases < 1) return absl::InvalidArgumentError("max_bases must be >= 1");
  if (!(stop_relative_change >= 0.0)) {
    return absl::InvalidArgumentError("stop_relative_change must be >= 0");
  }
  return absl::OkStatus();
}

std::string ConsistentMapsSummary::BriefReport() const {
  std::string report = absl::StrFormat(
      "%d base shape(s) kept of %zu tried (%s); soft maps %.2fs, joint maps %.2fs, "
      "network %.2fs, index %.2fs",
      kept_iterations, iterations.size(), stop_reason, soft_maps_seconds,
      joint_maps_seconds, network_seconds, index_seconds);
  if (sparse.applied) absl::StrAppend(&report, "; ", sparse.BriefReport());
  if (pruning.left_out > 0) absl::StrAppend(&report, "; ", pruning.BriefReport());
  return report;
}

std::string ConsistentMapsSummary::FullReport() const {
  std::string report = BriefReport();
  for (size_t k = 0; k < iterations.size(); ++k) {
    const BaseIteration& it = iterations[k];
    absl::StrAppendFormat(&report, "\nbase %d (shape %d%s):\n  %s\n  %s\n  %s\n  %s",
                          static_cast<int>(k) + 1, it.base,
                          static_cast<int>(k) < kept_iterations ? ", kept" : ", dropped",
                          it.diffusion.BriefReport(), it.joint.BriefReport(),
                          it.network.BriefReport(), it.quality.BriefReport());
  }
  return report;
}

int FirstBaseShape(const ModelGraph& initial) {
  int best = 0;
  double best_weight = -1.0;
  for (int j = 0; j < initial.num_shapes(); ++j) {
    double weight = 0.0;
    for (const int m : initial.out_maps(j)) weight += initial.maps()[m].weight;
    if (weight > best_weight) {
      best_weight = weight;
      best = j;
    }
  }
  return best;
}

int NextBaseShape(const std::vector<int>& bases,
                  const std::vector<std::vector<double>>& weights) {
  if (weights.empty()) return -1;
  const int n = static_cast<int>(weights.front().size());
  int best = -1;
  double best_cover = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (std::find(bases.begin(), bases.end(), i) != bases.end()) continue;
    double cover = 0.0;  // max over bases of w_bi: how well the bases already reach i
    for (const std::vector<double>& w : weights) cover = std::max(cover, w[i]);
    if (cover < best_cover) {
      best_cover = cover;
      best = i;
    }
  }
  return best;
}

absl::StatusOr<ConsistentMaps> ComputeConsistentMaps(const ModelGraph& initial,
                                                     std::span<const Shape> shapes,
                                                     double sigma,
                                                     const ConsistentMapsOptions& options,
                                                     ProgressSink& progress,
                                                     ConsistentMapsSummary* summary) {
  ConsistentMapsSummary local_summary;
  if (summary == nullptr) summary = &local_summary;
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(shapes.size());
  if (initial.num_shapes() != n) {
    return absl::InvalidArgumentError(
        "model graph and shapes disagree on the shape count");
  }
  if (!initial.IsConnected()) {
    return absl::FailedPreconditionError(
        "the initial maps do not connect the collection: every shape needs a path of "
        "initial maps to every other");
  }

  // Sparse user maps: cleaned and spread to every sample first (a copy otherwise).
  auto start = std::chrono::steady_clock::now();
  CMAPS_ASSIGN_OR_RETURN(
      const ModelGraph cleaned,
      PrepareSparseInitialMaps(initial, shapes, sigma, options.sparse, &summary->sparse));
  CMAPS_ASSIGN_OR_RETURN(
      const ModelGraph prepared,
      PruneInconsistentMaps(cleaned, shapes, sigma, options.pruning, &summary->pruning));
  summary->sparse_seconds = SecondsSince(start);

  const int max_bases = std::min(options.max_bases, n);
  ConsistentMaps best;
  std::vector<BaseMaps> base_maps;
  std::vector<int> bases;
  std::vector<std::vector<double>> weights;
  NetworkCache network_cache;  // eq 14 work of the bases so far, kept across bases
  progress.BeginStage("base shapes", max_bases);
  int base = FirstBaseShape(prepared);
  while (base >= 0) {
    if (progress.Cancelled()) return absl::CancelledError("build cancelled");
    BaseIteration iteration;
    iteration.base = base;

    start = std::chrono::steady_clock::now();
    CMAPS_ASSIGN_OR_RETURN(DiffusionResult diffusion,
                           DiffuseFromBase(prepared, shapes, base, options.diffusion));
    summary->soft_maps_seconds += SecondsSince(start);

    start = std::chrono::steady_clock::now();
    CMAPS_ASSIGN_OR_RETURN(BaseMaps maps,
                           OptimizeJointMaps(prepared, shapes, base, diffusion.soft_maps,
                                             sigma, options.joint, &iteration.joint));
    summary->joint_maps_seconds += SecondsSince(start);

    bases.push_back(base);
    weights.push_back(diffusion.weights);
    base_maps.push_back(std::move(maps));
    diffusion.soft_maps.clear();  // C_bi are no longer needed; keep the statistics
    iteration.diffusion = std::move(diffusion);

    start = std::chrono::steady_clock::now();
    CMAPS_ASSIGN_OR_RETURN(Network network,
                           BuildNetwork(shapes, base_maps, sigma, options.network,
                                        &iteration.network, &network_cache));
    summary->network_seconds += SecondsSince(start) - iteration.network.index_seconds;
    summary->index_seconds += iteration.network.index_seconds;
    CMAPS_ASSIGN_OR_RETURN(iteration.quality,
                           EvaluateQuality(network, shapes, sigma, options.quality));
    progress.Note(absl::StrFormat(
        "base %d: %s -> neighbour %.3f, cycle %.3f (mean, units of sigma)",
        static_cast<int>(bases.size()), shapes[base].name,
        iteration.quality.neighbor.mean, iteration.quality.cycle.mean));
    progress.Advance(static_cast<int>(bases.size()));

    const QualityReport quality = iteration.quality;
    summary->iterations.push_back(std::move(iteration));
    if (bases.size() > 1) {
      const QualityReport& previous = best.quality;
      if (Score(quality) > Score(previous)) {
        summary->stop_reason = "quality got worse; previous network kept";
        break;
      }
      const bool stable =
          Stable(quality.neighbor.mean, previous.neighbor.mean,
                 options.stop_relative_change) &&
          Stable(quality.cycle.mean, previous.cycle.mean, options.stop_relative_change);
      best = {bases, base_maps, std::move(network), quality};
      summary->kept_iterations = static_cast<int>(bases.size());
      if (stable) {
        summary->stop_reason = absl::StrFormat("quality changed by less than %g%%",
                                               100.0 * options.stop_relative_change);
        break;
      }
    } else {
      best = {bases, base_maps, std::move(network), quality};
      summary->kept_iterations = 1;
    }
    if (static_cast<int>(bases.size()) >= max_bases) {
      summary->stop_reason = "reached max_bases";
      break;
    }
    base = NextBaseShape(bases, weights);
    if (base < 0) summary->stop_reason = "every shape is a base";
  }
  return best;
}

}  // namespace cmaps
