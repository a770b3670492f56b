// Bearer-token checks (metadata "authorization: Bearer <token>"). With a write token
// configured, mutating RPCs need it (with only a read token, they need that one); with
// a read token configured, reads need the read or the write token. With neither,
// everything is open (the server says so at start). Health
// and reflection never need a token: Kubernetes' gRPC probes send no metadata.
// Tokens are compared in constant time, so the time of a refusal says nothing about
// how much of a guess was right.
#ifndef CMAPS_SERVER_AUTH_H_
#define CMAPS_SERVER_AUTH_H_

#include <grpcpp/server_context.h>

#include <filesystem>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace cmaps::server {

enum class Access { kRead, kWrite };

class TokenAuth {
 public:
  TokenAuth() = default;  // open
  TokenAuth(std::string write_token, std::string read_token)
      : write_token_(std::move(write_token)), read_token_(std::move(read_token)) {}

  // Reads the token files (either path may be empty); a token file must hold one
  // non-empty line (surrounding white space is dropped).
  static absl::StatusOr<TokenAuth> FromFiles(
      const std::filesystem::path& write_token_file,
      const std::filesystem::path& read_token_file);

  // OK, UNAUTHENTICATED (no token sent where one is needed) or PERMISSION_DENIED.
  grpc::Status Check(const grpc::CallbackServerContext& context, Access access) const;

  bool open() const { return write_token_.empty() && read_token_.empty(); }

 private:
  std::string write_token_;
  std::string read_token_;
};

// Equal strings, in time that depends on the lengths only.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b);

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_AUTH_H_
