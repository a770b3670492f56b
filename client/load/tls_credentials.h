// cmaps-load's channel credentials: plaintext, or TLS trusting the PEM certificate(s)
// of --tls-ca. The file is opened through base/input_file.h like every file a user
// names, so a FIFO, a device or a folder is refused at once naming it (not waited on),
// and a file over 1 MiB or without a PEM certificate is refused before gRPC sees it.
#ifndef CMAPS_CLIENT_LOAD_TLS_CREDENTIALS_H_
#define CMAPS_CLIENT_LOAD_TLS_CREDENTIALS_H_

#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <memory>

#include "absl/status/statusor.h"

namespace cmaps::load {

// Plaintext when `tls_ca` is empty.
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(
    const std::filesystem::path& tls_ca);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_TLS_CREDENTIALS_H_
