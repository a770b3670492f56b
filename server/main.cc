// cmaps-server: serves the consistent maps of many collections over gRPC
// (proto/cmaps/v1). Run `cmaps-server --help` for the flags; README.md and
// docs/API.md describe the service.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/synchronization/mutex.h"
#include "cmaps_server.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:50051",
          "host:port to listen on (port 0: a free port, printed at start)");
ABSL_FLAG(std::string, data_dir, "",
          "folder of the collections and job records (required)");
ABSL_FLAG(std::string, token_file, "",
          "file with the bearer token that mutating RPCs need (reads stay open "
          "unless --read-token-file is given too)");
ABSL_FLAG(std::string, read_token_file, "", "file with a bearer token for reads only");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain: serve TLS (with --tls-key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls-cert");
ABSL_FLAG(int, worker_threads, 2, "threads for dense maps, transfers and statistics");
ABSL_FLAG(int, keep_versions, 2, "versions of each collection kept and served");
ABSL_FLAG(double, grace_seconds, 10.0, "SIGTERM: time in-flight RPCs get to finish");
ABSL_FLAG(int, max_connection_age_seconds, 0,
          "close connections after this age so clients rebalance (0: never)");
ABSL_FLAG(int64_t, max_upload_bytes, int64_t{1} << 30, "bytes one build may upload");
ABSL_FLAG(int, max_shapes, 1000, "meshes one build may upload");
ABSL_FLAG(int, max_vertices, 1'000'000, "vertices of one uploaded mesh");
ABSL_FLAG(int, max_concurrent_builds, 1, "builds running at once");
ABSL_FLAG(int, max_queued_builds, 8, "builds queued or running");
ABSL_FLAG(int, max_concurrent_streams, 256, "concurrent RPCs per connection");
ABSL_FLAG(int, max_message_bytes, 4 << 20, "largest request message");
ABSL_FLAG(int, max_lookup_points, 100'000, "points in one lookup request");
ABSL_FLAG(int64_t, dense_cache_mb, 256, "megabytes of dense maps kept for reuse");

namespace {

cmaps::server::ServerOptions OptionsFromFlags() {
  cmaps::server::ServerOptions o;
  o.listen = absl::GetFlag(FLAGS_listen);
  o.data_dir = absl::GetFlag(FLAGS_data_dir);
  o.write_token_file = absl::GetFlag(FLAGS_token_file);
  o.read_token_file = absl::GetFlag(FLAGS_read_token_file);
  o.tls_cert_file = absl::GetFlag(FLAGS_tls_cert);
  o.tls_key_file = absl::GetFlag(FLAGS_tls_key);
  o.worker_threads = absl::GetFlag(FLAGS_worker_threads);
  o.keep_versions = absl::GetFlag(FLAGS_keep_versions);
  o.grace_seconds = absl::GetFlag(FLAGS_grace_seconds);
  o.max_connection_age_seconds = absl::GetFlag(FLAGS_max_connection_age_seconds);
  o.limits.max_upload_bytes = absl::GetFlag(FLAGS_max_upload_bytes);
  o.limits.max_shapes = absl::GetFlag(FLAGS_max_shapes);
  o.limits.max_vertices = absl::GetFlag(FLAGS_max_vertices);
  o.limits.max_concurrent_builds = absl::GetFlag(FLAGS_max_concurrent_builds);
  o.limits.max_queued_builds = absl::GetFlag(FLAGS_max_queued_builds);
  o.limits.max_concurrent_streams = absl::GetFlag(FLAGS_max_concurrent_streams);
  o.limits.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  o.limits.max_lookup_points = absl::GetFlag(FLAGS_max_lookup_points);
  o.limits.dense_cache_bytes = absl::GetFlag(FLAGS_dense_cache_mb) << 20;
  return o;
}

// Flags are spelled with dashes (--data-dir), as in the cmaps CLI; Abseil's flags
// are named with underscores, so the name part of every "--flag" is translated.
std::vector<std::string> DashesToUnderscores(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  for (size_t k = 1; k < args.size(); ++k) {
    std::string& arg = args[k];
    if (arg == "--") break;
    if (arg.size() < 3 || arg[0] != '-' || arg[1] != '-') continue;
    const size_t end = std::min(arg.find('='), arg.size());
    for (size_t c = 2; c < end; ++c) {
      if (arg[c] == '-') arg[c] = '_';
    }
  }
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  // Debian's Abseil is built with Mutex deadlock detection on: every lock of gRPC's
  // mutexes then updates a lock graph (GraphCycles, ~4% of the server's CPU under
  // unary lookups, measured by perf).
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  absl::SetProgramUsageMessage(
      "serves cycle-consistent shape maps over gRPC.\n"
      "usage: cmaps-server --data-dir DIR [--listen HOST:PORT] [--token-file F] ...");
  std::vector<std::string> args = DashesToUnderscores(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  absl::ParseCommandLine(static_cast<int>(arg_pointers.size()), arg_pointers.data());

  // SIGTERM and SIGINT are blocked in every thread (the server's threads inherit the
  // mask) and taken by sigwait on this thread: Shutdown never runs in a signal handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const cmaps::server::ServerOptions options = OptionsFromFlags();
  const double grace = options.grace_seconds;
  absl::StatusOr<std::unique_ptr<cmaps::server::CmapsServer>> server =
      cmaps::server::CmapsServer::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "cmaps-server: %s\n", server.status().ToString().c_str());
    return 1;
  }
  // The port on stdout, alone on a line, for scripts that asked for port 0.
  std::printf("port %d\n", (*server)->port());
  std::fflush(stdout);

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  std::fprintf(stderr, "cmaps-server: %s: draining for up to %.1f s\n",
               signal_number == SIGTERM ? "SIGTERM" : "SIGINT", grace);
  (*server)->Shutdown(std::chrono::milliseconds(static_cast<int64_t>(grace * 1000)));
  std::fprintf(stderr, "cmaps-server: stopped\n");
  return 0;
}
