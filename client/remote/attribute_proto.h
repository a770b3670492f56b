// Attribute kinds between core (cmaps/transfer/attributes.h) and cmaps.v1.
#ifndef CMAPS_CLIENT_REMOTE_ATTRIBUTE_PROTO_H_
#define CMAPS_CLIENT_REMOTE_ATTRIBUTE_PROTO_H_

#include "absl/status/statusor.h"
#include "cmaps/transfer/attributes.h"
#include "cmaps/v1/transfer.pb.h"

namespace cmaps::cli::remote {

v1::AttributeKind ToProtoKind(AttributeKind kind);
// InvalidArgument for ATTRIBUTE_KIND_UNSPECIFIED and unknown values.
absl::StatusOr<AttributeKind> FromProtoKind(v1::AttributeKind kind);

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_ATTRIBUTE_PROTO_H_
