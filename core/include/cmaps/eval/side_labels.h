// Left / right side labels (faust10's faust_registrations.sym.labels) and the flip
// rate they measure. The labels say on which side of the body each vertex lies, not
// which vertex mirrors which, so they cannot give a mirrored ground truth; what they
// do give is how often a map sends a point to the wrong side of the body, the usual
// symptom of an intrinsic method confusing a shape with its mirror image.
#ifndef CMAPS_EVAL_SIDE_LABELS_H_
#define CMAPS_EVAL_SIDE_LABELS_H_

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/eval/ground_truth.h"

namespace cmaps {

// One value per line, each -1 or 1, exactly `num_vertices` of them (trailing blank
// lines ignored). Errors name the file and the line, as ReadVts.
absl::StatusOr<std::vector<int>> ReadSideLabels(const std::filesystem::path& path,
                                                int num_vertices);

struct SideFlipSummary {
  int64_t num_compared = 0;  // template points whose source vertex is mapped
  int64_t num_flipped = 0;   // ... whose image lies on the other side than the truth
  double flip_rate = 0.0;    // num_flipped / num_compared (0 when nothing compared)

  std::string BriefReport() const;
};

// For every template point k with a = source_gt[k], b = target_gt[k]: compares the
// side of the image, target_labels[source_to_target[a]], with the side of the truth,
// target_labels[b]. Unmapped sources (negative images) are skipped. A perfect map
// scores 0, a mirrored map of a symmetric body close to 1; points on the midline add
// a few flips even to accurate maps, in proportion to their error.
// Fails (InvalidArgument) on out-of-range ids or labels of the wrong size.
absl::StatusOr<SideFlipSummary> SideFlipRate(std::span<const int> source_to_target,
                                             const ShapeGroundTruth& source_gt,
                                             const ShapeGroundTruth& target_gt,
                                             std::span<const int> target_labels);

}  // namespace cmaps

#endif  // CMAPS_EVAL_SIDE_LABELS_H_
