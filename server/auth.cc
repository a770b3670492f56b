#include "auth.h"

#include <cstdint>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "cmaps/base/input_file.h"

namespace cmaps::server {
namespace {

constexpr absl::string_view kBearer = "Bearer ";
constexpr uint64_t kMaxTokenFileBytes = 64 << 10;

absl::StatusOr<std::string> ReadToken(const std::filesystem::path& path) {
  if (path.empty()) return std::string();
  // A FIFO or a device is refused by the open itself, not waited on at start.
  absl::StatusOr<std::string> text =
      ReadInputFile(path, absl::StrCat("token file ", path.string()), kMaxTokenFileBytes);
  if (!text.ok()) return text.status();
  const std::string token(absl::StripAsciiWhitespace(*text));
  if (token.empty() || token.find_first_of("\r\n") != std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("token file ", path.string(), " must hold one non-empty line"));
  }
  return token;
}

}  // namespace

bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  const size_t n = std::min(a.size(), b.size());
  for (size_t k = 0; k < n; ++k) difference |= a[k] ^ b[k];
  return difference == 0;
}

absl::StatusOr<TokenAuth> TokenAuth::FromFiles(
    const std::filesystem::path& write_token_file,
    const std::filesystem::path& read_token_file) {
  absl::StatusOr<std::string> write = ReadToken(write_token_file);
  if (!write.ok()) return write.status();
  absl::StatusOr<std::string> read = ReadToken(read_token_file);
  if (!read.ok()) return read.status();
  return TokenAuth(*std::move(write), *std::move(read));
}

grpc::Status TokenAuth::Check(const grpc::CallbackServerContext& context,
                              Access access) const {
  // Writes need the write token (the read token when only that one is set); reads
  // need either token once a read token is set.
  const bool needs_token = access == Access::kWrite ? !open() : !read_token_.empty();
  if (!needs_token) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find("authorization");
  if (found == metadata.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this server needs a bearer token (metadata authorization)");
  }
  const absl::string_view value(found->second.data(), found->second.size());
  if (value.substr(0, kBearer.size()) != kBearer) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "authorization metadata must be 'Bearer <token>'");
  }
  const absl::string_view token = value.substr(kBearer.size());
  // Both comparisons always run, so the timing does not tell which token matched.
  const bool is_write = !write_token_.empty() && ConstantTimeEquals(token, write_token_);
  const bool is_read = !read_token_.empty() && ConstantTimeEquals(token, read_token_);
  const bool allowed =
      access == Access::kRead || write_token_.empty() ? is_write || is_read : is_write;
  if (allowed) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                      access == Access::kWrite ? "the token does not allow changes"
                                               : "the token is not valid here");
}

}  // namespace cmaps::server
