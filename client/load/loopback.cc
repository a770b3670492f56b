#include "loopback.h"

#include <arpa/inet.h>

#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace cmaps::load {
namespace {

absl::Status Refused(absl::string_view address, absl::string_view why) {
  return absl::InvalidArgumentError(
      absl::StrCat("--server ", address, ": ", why,
                   " (only loopback: 127.0.0.0/8, localhost or [::1], with a port)"));
}

bool IsLoopbackV4(const std::string& host) {
  in_addr parsed{};
  if (inet_pton(AF_INET, host.c_str(), &parsed) != 1) return false;
  return (ntohl(parsed.s_addr) >> 24) == 127;
}

}  // namespace

absl::Status CheckLoopbackAddress(absl::string_view address) {
  absl::string_view rest = address;
  if (absl::StartsWith(rest, "ipv4:")) rest.remove_prefix(5);
  if (absl::StartsWith(rest, "ipv6:")) rest.remove_prefix(5);
  std::string host;
  absl::string_view port;
  if (absl::StartsWith(rest, "[")) {
    const size_t close = rest.find(']');
    if (close == absl::string_view::npos) return Refused(address, "no closing ']'");
    host = std::string(rest.substr(1, close - 1));
    if (close + 1 >= rest.size() || rest[close + 1] != ':') {
      return Refused(address, "no port");
    }
    port = rest.substr(close + 2);
    if (host != "::1") return Refused(address, "not the IPv6 loopback address");
  } else {
    const size_t colon = rest.rfind(':');
    if (colon == absl::string_view::npos) return Refused(address, "no port");
    host = std::string(rest.substr(0, colon));
    port = rest.substr(colon + 1);
    if (host != "localhost" && !IsLoopbackV4(host)) {
      return Refused(address, "not a loopback address");
    }
  }
  int number = 0;
  if (!absl::SimpleAtoi(port, &number) || number <= 0 || number > 65535) {
    return Refused(address, "bad port");
  }
  return absl::OkStatus();
}

}  // namespace cmaps::load
