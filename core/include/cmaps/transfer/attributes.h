// Per-vertex attributes of a shape (scalars, vectors, colours, texture coordinates,
// labels) and their transfer to another shape through a dense vertex map.
//
// Transfer rule: target vertex v takes the values of source vertex
// target_to_source[v] (the dense map phi_ji, pipeline/dense_maps.h), for every kind.
// Labels and UVs must be carried this way (an average of two labels, or of UVs across
// a texture seam, means nothing). For real values an interpolation would need the
// image of v as a point inside a source triangle; the dense map gives a vertex, so
// they are carried by the mapped vertex too, which keeps every output value one that
// the source really had (no blurred colours).
#ifndef CMAPS_TRANSFER_ATTRIBUTES_H_
#define CMAPS_TRANSFER_ATTRIBUTES_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

enum class AttributeKind {
  kScalar,  // 1 component
  kVector,  // any number of components
  kColor,   // RGB in [0, 1], 3 components
  kUv,      // texture coordinates, 2 components
  kLabel,   // integer labels, 1 component, in `labels`
};

struct AttributeChannel {
  std::string name;
  AttributeKind kind = AttributeKind::kScalar;
  int components = 1;
  std::vector<double> values;   // #V x components, row-major (all kinds but kLabel)
  std::vector<int64_t> labels;  // #V (kLabel)

  // Number of vertices the channel holds values for.
  int64_t num_vertices() const;
  // OK when the kind, the component count and the value count for `vertices` agree.
  absl::Status Validate(int64_t vertices) const;
};

// The default component count of a kind (vectors: 3).
int DefaultComponents(AttributeKind kind);

// The channels carried to the target: every channel's values at target vertex v are
// those of source vertex target_to_source[v]. Fails (InvalidArgument) when a channel
// does not hold `source_vertices` value sets or a map entry is out of range.
absl::StatusOr<std::vector<AttributeChannel>> TransferAttributes(
    std::span<const AttributeChannel> source, int64_t source_vertices,
    std::span<const int> target_to_source);

}  // namespace cmaps

#endif  // CMAPS_TRANSFER_ATTRIBUTES_H_
