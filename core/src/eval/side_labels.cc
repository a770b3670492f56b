// Side labels of faust10 and the left-right flip rate of a map.
#include "cmaps/eval/side_labels.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "eval/internal/text_file.h"

namespace cmaps {

absl::StatusOr<std::vector<int>> ReadSideLabels(const std::filesystem::path& path,
                                                int num_vertices) {
  absl::StatusOr<std::vector<long long>> values =
      eval_internal::ReadIntegerFile(path, num_vertices);
  if (!values.ok()) return values.status();
  std::vector<int> labels(values->size());
  for (size_t v = 0; v < values->size(); ++v) {
    const long long label = (*values)[v];
    if (label != -1 && label != 1) {
      return absl::InvalidArgumentError(absl::StrCat(
          path.string(), ":", v + 1, ": side label must be -1 or 1, got ", label));
    }
    labels[v] = static_cast<int>(label);
  }
  if (static_cast<int64_t>(labels.size()) != num_vertices) {
    return absl::InvalidArgumentError(absl::StrCat(path.string(), " has ", labels.size(),
                                                   " labels for ", num_vertices,
                                                   " vertices"));
  }
  return labels;
}

std::string SideFlipSummary::BriefReport() const {
  return absl::StrFormat("side flips %d / %d (%.2f%%)", num_flipped, num_compared,
                         100.0 * flip_rate);
}

absl::StatusOr<SideFlipSummary> SideFlipRate(std::span<const int> source_to_target,
                                             const ShapeGroundTruth& source_gt,
                                             const ShapeGroundTruth& target_gt,
                                             std::span<const int> target_labels) {
  const size_t num_points = source_gt.template_to_vertex.size();
  if (target_gt.template_to_vertex.size() != num_points) {
    return absl::InvalidArgumentError(absl::StrCat("source ground truth has ", num_points,
                                                   " template points, target has ",
                                                   target_gt.template_to_vertex.size()));
  }
  const int64_t num_source = static_cast<int64_t>(source_to_target.size());
  const int64_t num_target = static_cast<int64_t>(target_labels.size());
  SideFlipSummary summary;
  for (size_t k = 0; k < num_points; ++k) {
    const int a = source_gt.template_to_vertex[k];
    const int b = target_gt.template_to_vertex[k];
    if (a < 0 || a >= num_source) {
      return absl::InvalidArgumentError(
          absl::StrCat("template point ", k, ": source vertex ", a,
                       " outside the map of size ", num_source));
    }
    if (b < 0 || b >= num_target) {
      return absl::InvalidArgumentError(
          absl::StrCat("template point ", k, ": target vertex ", b, " outside the ",
                       num_target, " labels"));
    }
    const int image = source_to_target[a];
    if (image < 0) continue;
    if (image >= num_target) {
      return absl::InvalidArgumentError(absl::StrCat("source vertex ", a, " maps to ",
                                                     image, ", outside the ", num_target,
                                                     " labels"));
    }
    ++summary.num_compared;
    if (target_labels[image] != target_labels[b]) ++summary.num_flipped;
  }
  if (summary.num_compared > 0) {
    summary.flip_rate = static_cast<double>(summary.num_flipped) / summary.num_compared;
  }
  return summary;
}

}  // namespace cmaps
