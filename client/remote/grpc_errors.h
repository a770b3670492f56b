// The one place where a grpc::Status from the server becomes the absl::Status the
// remote commands report: the message names the gRPC code (e.g. "NOT_FOUND") and the
// RPC, so a user can tell a missing collection from an unreachable server.
#ifndef CMAPS_CLIENT_REMOTE_GRPC_ERRORS_H_
#define CMAPS_CLIENT_REMOTE_GRPC_ERRORS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace cmaps::cli::remote {

// OK stays OK. Otherwise the same code (absl and gRPC share the numbering) and the
// message "<CODE> from <rpc>: <server's message>", plus a hint for the codes a user can
// fix at the command line (UNAVAILABLE: the address; UNAUTHENTICATED and
// PERMISSION_DENIED: --token-file).
absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view rpc,
                            absl::string_view address);

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_GRPC_ERRORS_H_
