// The one place where core's absl::Status becomes a grpc::Status (the codes have the
// same numbers and meanings) and where per-item statuses are filled.
#ifndef CMAPS_SERVER_GRPC_STATUS_H_
#define CMAPS_SERVER_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include <string>

#include "absl/status/status.h"
#include "cmaps/v1/common.pb.h"

namespace cmaps::server {

grpc::Status ToGrpcStatus(const absl::Status& status);

// A grpc::Status with `code` and `message`.
inline grpc::Status GrpcError(grpc::StatusCode code, std::string message) {
  return grpc::Status(code, std::move(message));
}

void ToItemStatus(const grpc::Status& status, v1::ItemStatus* out);

// RESOURCE_EXHAUSTED for work the worker pool's full queue refused.
inline grpc::Status ServerBusy() {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "the server is busy; retry later");
}

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_GRPC_STATUS_H_
