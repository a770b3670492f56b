#include "tls_credentials.h"

#include <cstdint>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "cmaps/base/input_file.h"

namespace cmaps::load {

namespace {
// A CA bundle is a few KiB; the remote CLI's --tls-ca has the same bound.
constexpr uint64_t kMaxPemBytes = 1 << 20;
}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(
    const std::filesystem::path& tls_ca) {
  if (tls_ca.empty()) return grpc::InsecureChannelCredentials();
  const std::string name = absl::StrCat("--tls-ca ", tls_ca.string());
  absl::StatusOr<std::string> pem = ReadInputFile(tls_ca, name, kMaxPemBytes);
  if (!pem.ok()) return pem.status();
  if (pem->find("-----BEGIN CERTIFICATE-----") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(name, " holds no PEM certificate"));
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = *std::move(pem);
  return grpc::SslCredentials(ssl);
}

}  // namespace cmaps::load
