// Spreads a sparse map's correspondences (anchors) to every sample of its source, the
// last step of sparse_initial_maps.h: sample s of S, whose nearest anchors (by d_S) are
// a_1..a_L with images b_1..b_L and confidences c_1..c_L, maps to
//   argmin over samples t of T of  sum_l c_l (d_S(s, a_l) - d_T(t, b_l))^2,
// the sample of T whose distances to the anchors' images best repeat s's distances to
// the anchors (a near-isometry preserves them; intrinsic trilateration). An anchor
// keeps its own image. Errors then come in patches around a wrong anchor, the kind
// the diffusion and sharpening of Sec. 3 are built to correct. O(M_S L M_T) per map.
#ifndef CMAPS_SYNC_ANCHOR_EXTENSION_H_
#define CMAPS_SYNC_ANCHOR_EXTENSION_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct AnchorExtensionOptions {
  int anchors = 6;  // L >= 1: nearest anchors each sample is placed from
  absl::Status Validate() const;
};

// `anchors[s]`: the image of source sample s or kUnmapped; `confidence[s]` > 0 where
// mapped (empty: all 1). Returns a complete map (every sample of `source` mapped) when
// there is at least one anchor. Fails (InvalidArgument) on sizes that do not fit the
// shapes, an image out of range, a negative confidence, or no anchor at all.
absl::StatusOr<PointMap> ExtendFromAnchors(const PointMap& anchors,
                                           const std::vector<double>& confidence,
                                           const Shape& source, const Shape& target,
                                           const AnchorExtensionOptions& options);

}  // namespace cmaps

#endif  // CMAPS_SYNC_ANCHOR_EXTENSION_H_
