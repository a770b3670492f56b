#include "grpc_status.h"

namespace cmaps::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  // absl::StatusCode and grpc::StatusCode share their numbering (both follow
  // google.rpc.Code), so the code carries over unchanged.
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()),
                      std::string(status.message()));
}

void ToItemStatus(const grpc::Status& status, v1::ItemStatus* out) {
  out->set_code(static_cast<int>(status.error_code()));
  out->set_message(status.error_message());
}

}  // namespace cmaps::server
