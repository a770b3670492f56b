// Everything `cmaps-server` can be told on its command line, with the defaults it
// uses. Limits bound what one client can make the server hold or do.
#ifndef CMAPS_SERVER_SERVER_OPTIONS_H_
#define CMAPS_SERVER_SERVER_OPTIONS_H_

#include <cstdint>
#include <filesystem>
#include <string>

#include "absl/status/status.h"

namespace cmaps::server {

// The contract's bound on one streamed message (proto/cmaps/v1): 1 MiB, a quarter of a
// stock client's 4 MiB receive limit.
inline constexpr int64_t kMaxStreamMessageBytes = int64_t{1} << 20;

struct ServerLimits {
  int64_t max_upload_bytes = int64_t{1} << 30;  // one build's uploaded files, in all
  int max_shapes = 1000;                        // meshes per build
  int max_vertices = 1'000'000;                 // per mesh
  int max_concurrent_builds = 1;                // builds running at once
  int max_queued_builds = 8;                    // builds waiting (and running)
  int max_concurrent_streams = 256;             // per connection (HTTP/2 streams)
  int max_message_bytes = 4 << 20;              // largest request message
  // Points in one lookup request: 100k images are 2.2 MB, under a stock client's
  // 4 MiB receive limit (and about 7 MB in the server's memory). A StreamLookup answer
  // must also fit one streamed message (max_stream_message_bytes): about 40k points.
  int max_lookup_points = 100'000;
  int64_t dense_cache_bytes = int64_t{256} << 20;  // dense maps kept for reuse
  // Largest message of every server stream (map chunks, cycle-error chunks, lookup
  // answers, transfer chunks), in [256, 1 MiB]: the contract's bound. Tests lower it to
  // see answers span many chunks.
  int64_t max_stream_message_bytes = kMaxStreamMessageBytes;
  absl::Status Validate() const;
};

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // host:port; port 0 picks a free one
  std::filesystem::path data_dir;          // collections and job records live here
  std::filesystem::path write_token_file;  // bearer token for mutating RPCs (optional)
  std::filesystem::path read_token_file;   // bearer token for reads (optional)
  std::filesystem::path tls_cert_file;     // PEM; TLS when given with tls_key_file
  std::filesystem::path tls_key_file;
  int worker_threads = 2;              // pool for dense maps, transfers and statistics
  int keep_versions = 2;               // versions of a collection kept on disk and loaded
  double grace_seconds = 10.0;         // SIGTERM: time in-flight RPCs get to finish
  int max_connection_age_seconds = 0;  // 0: connections live for ever
  ServerLimits limits;
  absl::Status Validate() const;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_SERVER_OPTIONS_H_
