// Per-template-point geodesic errors of a map, grouped by image vertex so that the
// number of distance solves is the number of distinct images.
#include "cmaps/eval/map_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

absl::Status CheckIds(std::span<const int> ids, int num_vertices, const char* what) {
  for (size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] < 0 || ids[k] >= num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " ground truth: template point ", k, " -> vertex ", ids[k],
                       " outside [0, ", num_vertices, ")"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<MapErrors> EvaluateVertexMap(
    std::span<const int> source_to_target, const ShapeGroundTruth& source_gt,
    const ShapeGroundTruth& target_gt, int target_num_vertices, double target_sqrt_area,
    const TargetDistanceFn& target_distances_from) {
  const std::vector<int>& source_ids = source_gt.template_to_vertex;
  const std::vector<int>& target_ids = target_gt.template_to_vertex;
  const size_t num_points = source_ids.size();
  if (target_ids.size() != num_points) {
    return absl::InvalidArgumentError(absl::StrCat("source ground truth has ", num_points,
                                                   " template points, target has ",
                                                   target_ids.size()));
  }
  if (!(target_sqrt_area > 0.0) || !std::isfinite(target_sqrt_area)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "target sqrt(area) must be positive and finite, got ", target_sqrt_area));
  }
  if (target_num_vertices < 1) {
    return absl::InvalidArgumentError("target has no vertices");
  }
  if (!target_distances_from) {
    return absl::InvalidArgumentError("no target distance function given");
  }
  const int num_source = static_cast<int>(source_to_target.size());
  CMAPS_RETURN_IF_ERROR(CheckIds(source_ids, num_source, "source"));
  CMAPS_RETURN_IF_ERROR(CheckIds(target_ids, target_num_vertices, "target"));
  const std::vector<int>* mirrored = nullptr;
  if (target_gt.template_to_vertex_mirrored.has_value()) {
    mirrored = &*target_gt.template_to_vertex_mirrored;
    if (mirrored->size() != num_points) {
      return absl::InvalidArgumentError(
          absl::StrCat("target mirrored ground truth has ", mirrored->size(),
                       " template points, ", "expected ", num_points));
    }
    CMAPS_RETURN_IF_ERROR(CheckIds(*mirrored, target_num_vertices, "target mirrored"));
  }

  MapErrors result;
  result.errors.assign(num_points, kInfinity);
  if (mirrored != nullptr) result.symmetric_errors.assign(num_points, kInfinity);

  // Group template points by image vertex: one distance field per distinct image.
  absl::flat_hash_map<int, std::vector<int>> points_by_image;
  for (size_t k = 0; k < num_points; ++k) {
    const int image = source_to_target[source_ids[k]];
    if (image < 0) {
      ++result.num_unmapped;
      continue;
    }
    if (image >= target_num_vertices) {
      return absl::InvalidArgumentError(absl::StrCat("source vertex ", source_ids[k],
                                                     " maps to ", image, ", outside [0, ",
                                                     target_num_vertices, ")"));
    }
    points_by_image[image].push_back(static_cast<int>(k));
  }
  // Visit images in increasing order so the sequence of calls is deterministic.
  std::vector<int> images;
  images.reserve(points_by_image.size());
  for (const auto& [image, points] : points_by_image) images.push_back(image);
  std::sort(images.begin(), images.end());

  const double inverse_scale = 1.0 / target_sqrt_area;
  for (const int image : images) {
    const Eigen::VectorXd distances = target_distances_from(image);
    ++result.num_distance_solves;
    if (distances.size() != target_num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat("distance field from target vertex ", image, " has ",
                       distances.size(), " entries, expected ", target_num_vertices));
    }
    auto read = [&](int vertex) -> absl::StatusOr<double> {
      const double d = distances[vertex];
      if (std::isnan(d) || d < 0.0) {
        return absl::InvalidArgumentError(
            absl::StrCat("distance field from target vertex ", image, " has ", d,
                         " at vertex ", vertex));
      }
      return d * inverse_scale;
    };
    for (const int k : points_by_image[image]) {
      absl::StatusOr<double> plain = read(target_ids[k]);
      if (!plain.ok()) return plain.status();
      result.errors[k] = *plain;
      if (mirrored != nullptr) {
        absl::StatusOr<double> flipped = read((*mirrored)[k]);
        if (!flipped.ok()) return flipped.status();
        result.symmetric_errors[k] = std::min(*plain, *flipped);
      }
    }
  }
  return result;
}

absl::StatusOr<std::vector<int>> SampleMapToVertexMap(
    std::span<const int> vertex_to_sample, std::span<const int> sample_map,
    std::span<const int> target_samples) {
  const int num_source_samples = static_cast<int>(sample_map.size());
  const int num_target_samples = static_cast<int>(target_samples.size());
  for (int t = 0; t < num_target_samples; ++t) {
    if (target_samples[t] < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "target sample ", t, " has negative vertex id ", target_samples[t]));
    }
  }
  for (int s = 0; s < num_source_samples; ++s) {
    if (sample_map[s] >= num_target_samples) {
      return absl::InvalidArgumentError(
          absl::StrCat("source sample ", s, " maps to sample ", sample_map[s],
                       ", outside [0, ", num_target_samples, ")"));
    }
  }
  std::vector<int> vertex_map(vertex_to_sample.size(), -1);
  for (size_t v = 0; v < vertex_to_sample.size(); ++v) {
    const int s = vertex_to_sample[v];
    if (s < 0) continue;
    if (s >= num_source_samples) {
      return absl::InvalidArgumentError(absl::StrCat(
          "vertex ", v, " has sample ", s, ", outside [0, ", num_source_samples, ")"));
    }
    const int t = sample_map[s];
    if (t >= 0) vertex_map[v] = target_samples[t];
  }
  return vertex_map;
}

}  // namespace cmaps
