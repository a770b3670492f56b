#include "convert/attribute_kind.h"

#include "absl/strings/str_cat.h"

namespace cmaps::convert {

v1::AttributeKind ToProtoKind(AttributeKind kind) {
  switch (kind) {
    case AttributeKind::kScalar:
      return v1::ATTRIBUTE_KIND_SCALAR;
    case AttributeKind::kVector:
      return v1::ATTRIBUTE_KIND_VECTOR;
    case AttributeKind::kColor:
      return v1::ATTRIBUTE_KIND_COLOR;
    case AttributeKind::kUv:
      return v1::ATTRIBUTE_KIND_UV;
    case AttributeKind::kLabel:
      return v1::ATTRIBUTE_KIND_LABEL;
  }
  return v1::ATTRIBUTE_KIND_UNSPECIFIED;
}

absl::StatusOr<AttributeKind> FromProtoKind(v1::AttributeKind kind) {
  switch (kind) {
    case v1::ATTRIBUTE_KIND_SCALAR:
      return AttributeKind::kScalar;
    case v1::ATTRIBUTE_KIND_VECTOR:
      return AttributeKind::kVector;
    case v1::ATTRIBUTE_KIND_COLOR:
      return AttributeKind::kColor;
    case v1::ATTRIBUTE_KIND_UV:
      return AttributeKind::kUv;
    case v1::ATTRIBUTE_KIND_LABEL:
      return AttributeKind::kLabel;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("kind: must be SCALAR, VECTOR, COLOR, UV or LABEL, got ",
                       static_cast<int>(kind)));
  }
}

}  // namespace cmaps::convert
