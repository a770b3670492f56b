#include "remote/grpc_errors.h"

#include "absl/strings/str_cat.h"

namespace cmaps::cli::remote {

absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view rpc,
                            absl::string_view address) {
  if (status.ok()) return absl::OkStatus();
  const auto code = static_cast<absl::StatusCode>(status.error_code());
  std::string message = absl::StrCat(absl::StatusCodeToString(code), " from ", rpc, ": ",
                                     status.error_message());
  switch (code) {
    case absl::StatusCode::kUnavailable:
      absl::StrAppend(&message, " (is cmaps-server listening on ", address, "?)");
      break;
    case absl::StatusCode::kUnauthenticated:
      absl::StrAppend(&message, " (the server wants a token: --token-file)");
      break;
    case absl::StatusCode::kPermissionDenied:
      absl::StrAppend(&message, " (check the token of --token-file)");
      break;
    default:
      break;
  }
  return absl::Status(code, message);
}

}  // namespace cmaps::cli::remote
