#include "cmaps/transfer/attributes.h"

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

int DefaultComponents(AttributeKind kind) {
  switch (kind) {
    case AttributeKind::kScalar:
    case AttributeKind::kLabel:
      return 1;
    case AttributeKind::kColor:
    case AttributeKind::kVector:
      return 3;
    case AttributeKind::kUv:
      return 2;
  }
  return 1;
}

int64_t AttributeChannel::num_vertices() const {
  if (kind == AttributeKind::kLabel) return static_cast<int64_t>(labels.size());
  return components > 0 ? static_cast<int64_t>(values.size()) / components : 0;
}

absl::Status AttributeChannel::Validate(int64_t vertices) const {
  const bool fixed = kind != AttributeKind::kVector;
  if (components < 1 || (fixed && components != DefaultComponents(kind))) {
    return absl::InvalidArgumentError(
        absl::StrCat("channel '", name, "': ", components, " components for its kind"));
  }
  const int64_t expected =
      kind == AttributeKind::kLabel ? vertices : vertices * components;
  const int64_t held = kind == AttributeKind::kLabel
                           ? static_cast<int64_t>(labels.size())
                           : static_cast<int64_t>(values.size());
  if (held != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat("channel '", name, "': ", held, " values, expected ", expected));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<AttributeChannel>> TransferAttributes(
    std::span<const AttributeChannel> source, int64_t source_vertices,
    std::span<const int> target_to_source) {
  for (const AttributeChannel& channel : source) {
    CMAPS_RETURN_IF_ERROR(channel.Validate(source_vertices));
  }
  for (size_t v = 0; v < target_to_source.size(); ++v) {
    if (target_to_source[v] < 0 || target_to_source[v] >= source_vertices) {
      return absl::InvalidArgumentError(absl::StrCat(
          "map entry ", v, " = ", target_to_source[v], " is not a source vertex"));
    }
  }
  std::vector<AttributeChannel> target;
  target.reserve(source.size());
  for (const AttributeChannel& channel : source) {
    AttributeChannel out{channel.name, channel.kind, channel.components, {}, {}};
    if (channel.kind == AttributeKind::kLabel) {
      out.labels.reserve(target_to_source.size());
      for (const int u : target_to_source) out.labels.push_back(channel.labels[u]);
    } else {
      const size_t c = channel.components;
      out.values.reserve(target_to_source.size() * c);
      for (const int u : target_to_source) {
        out.values.insert(out.values.end(), channel.values.begin() + u * c,
                          channel.values.begin() + (u + 1) * c);
      }
    }
    target.push_back(std::move(out));
  }
  return target;
}

}  // namespace cmaps
