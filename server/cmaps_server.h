// The cmaps gRPC server: the services of proto/cmaps/v1, grpc.health.v1 and
// reflection, over the collections stored under --data-dir. Start() listens at once
// (health NOT_SERVING), loads every stored collection on a thread of its own, then
// turns health to SERVING. Shutdown() turns health NOT_SERVING, gives in-flight RPCs
// the grace period, cancels what remains, and stops the build jobs.
#ifndef CMAPS_SERVER_CMAPS_SERVER_H_
#define CMAPS_SERVER_CMAPS_SERVER_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <thread>

#include "absl/status/statusor.h"
#include "server_options.h"

namespace cmaps::server {

class CmapsServer {
 public:
  static absl::StatusOr<std::unique_ptr<CmapsServer>> Start(ServerOptions options);
  ~CmapsServer();  // Shutdown() if not done

  int port() const { return port_; }
  // Blocks until the stored collections are loaded (health SERVING) or failed to.
  void WaitUntilLoaded();
  // Idempotent; returns when the server has stopped.
  void Shutdown(std::chrono::milliseconds grace);

  struct Impl;

 private:
  explicit CmapsServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

// The names the health service reports on (besides "", the whole server).
inline constexpr const char* kServiceNames[] = {"cmaps.v1.Collections", "cmaps.v1.Maps",
                                                "cmaps.v1.Transfer"};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_CMAPS_SERVER_H_
