// The load generator talks to loopback addresses only: 127.0.0.0/8, localhost and
// [::1]. Anything else (another host, a private range, a Unix socket) is refused, so a
// typo can never aim load at a machine that is not this one.
#ifndef CMAPS_CLIENT_LOAD_LOOPBACK_H_
#define CMAPS_CLIENT_LOAD_LOOPBACK_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace cmaps::load {

// OK for "127.0.0.1:50051", "127.1.2.3:8", "localhost:50051", "[::1]:50051" (an
// optional "ipv4:" / "ipv6:" scheme allowed); InvalidArgument otherwise, naming why.
absl::Status CheckLoopbackAddress(absl::string_view address);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_LOOPBACK_H_
