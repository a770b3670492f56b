// Attribute kinds between core (cmaps/transfer/attributes.h) and cmaps.v1: the one
// conversion the server and the remote CLI share (core never sees protobuf).
#ifndef CMAPS_PROTO_CONVERT_ATTRIBUTE_KIND_H_
#define CMAPS_PROTO_CONVERT_ATTRIBUTE_KIND_H_

#include "absl/status/statusor.h"
#include "cmaps/transfer/attributes.h"
#include "cmaps/v1/transfer.pb.h"

namespace cmaps::convert {

v1::AttributeKind ToProtoKind(AttributeKind kind);
// InvalidArgument "kind: must be ..." for ATTRIBUTE_KIND_UNSPECIFIED and unknown values.
absl::StatusOr<AttributeKind> FromProtoKind(v1::AttributeKind kind);

}  // namespace cmaps::convert

#endif  // CMAPS_PROTO_CONVERT_ATTRIBUTE_KIND_H_
