// Intrinsic trilateration from a sparse map's anchors; see the header.
#include "cmaps/sync/anchor_extension.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "absl/strings/str_cat.h"

namespace cmaps {

absl::Status AnchorExtensionOptions::Validate() const {
  if (anchors < 1) return absl::InvalidArgumentError("anchors must be >= 1");
  return absl::OkStatus();
}

absl::StatusOr<PointMap> ExtendFromAnchors(const PointMap& anchors,
                                           const std::vector<double>& confidence,
                                           const Shape& source, const Shape& target,
                                           const AnchorExtensionOptions& options) {
  if (absl::Status status = options.Validate(); !status.ok()) return status;
  const int ms = source.num_samples();
  const int mt = target.num_samples();
  if (static_cast<int>(anchors.size()) != ms ||
      (!confidence.empty() && static_cast<int>(confidence.size()) != ms) ||
      source.distances.rows() != ms || target.distances.rows() != mt) {
    return absl::InvalidArgumentError("anchors do not fit the shapes");
  }
  std::vector<int> anchor_rows;
  for (int s = 0; s < ms; ++s) {
    if (anchors[s] == kUnmapped) continue;
    if (anchors[s] < 0 || anchors[s] >= mt) {
      return absl::InvalidArgumentError(
          absl::StrCat("anchor image ", anchors[s], " outside [0, ", mt, ")"));
    }
    if (!confidence.empty() && !(confidence[s] >= 0.0)) {
      return absl::InvalidArgumentError("confidences must be >= 0");
    }
    anchor_rows.push_back(s);
  }
  if (anchor_rows.empty()) return absl::InvalidArgumentError("no anchor to extend from");
  const int l_count =
      std::min<int>(options.anchors, static_cast<int>(anchor_rows.size()));
  PointMap out(ms, kUnmapped);
  std::vector<int> order(anchor_rows.size());
  std::vector<double> cost(mt);
  for (int s = 0; s < ms; ++s) {
    if (anchors[s] != kUnmapped) {
      out[s] = anchors[s];
      continue;
    }
    // The L anchors nearest to s on the source.
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + l_count, order.end(),
                      [&](int a, int b) {
                        const float da = source.distances(s, anchor_rows[a]);
                        const float db = source.distances(s, anchor_rows[b]);
                        return da < db || (da == db && a < b);
                      });
    std::fill(cost.begin(), cost.end(), 0.0);
    for (int l = 0; l < l_count; ++l) {
      const int a = anchor_rows[order[l]];
      const double c = confidence.empty() ? 1.0 : confidence[a];
      const double d = source.distances(s, a);
      const int b = anchors[a];
      for (int t = 0; t < mt; ++t) {
        const double gap = d - target.distances(t, b);  // column b: contiguous
        cost[t] += c * gap * gap;
      }
    }
    out[s] = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  }
  return out;
}

}  // namespace cmaps
