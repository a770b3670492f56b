// The command line of cmaps-load: where the server is, which scenarios run with what
// concurrency, how long, and what is reported. Run `cmaps-load --help` for the list.
#ifndef CMAPS_CLIENT_LOAD_LOAD_OPTIONS_H_
#define CMAPS_CLIENT_LOAD_LOAD_OPTIONS_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps::load {

inline constexpr const char* kScenarioNames[] = {"lookup",         "stream_lookup",
                                                 "getmap_samples", "getmap_vertices",
                                                 "transfer",       "cycle_stats"};

struct LoadOptions {
  // The server: one of the two.
  std::string server;                   // --server ADDR (loopback only)
  bool spawn_server = false;            // --spawn-server
  std::filesystem::path server_binary;  // default: cmaps-server beside cmaps-load
  std::filesystem::path data_dir;       // the server's --data-dir (for --verify)
  std::vector<int> server_cpus, client_cpus;
  int server_worker_threads = 0;  // 0: the server's default
  int server_pid = 0;  // --server of a local process: its pid, for CPU and RSS figures
  std::filesystem::path tls_ca;  // --tls-ca FILE: TLS to --server, trusting FILE (PEM)

  // The collection: built over RPC (always with --spawn-server; with --build otherwise).
  std::string collection = "load";
  bool build = false;
  int shapes = 4;
  int min_vertices = 1500;
  int max_vertices = 2500;
  int samples = 128;

  // Scenarios and their load.
  std::vector<std::string> scenarios;  // default: all
  int clients = 8;                     // channels (TCP connections)
  int outstanding = 16;                // lookup: calls in flight
  int lookup_points = 1;               // points per unary lookup
  int streams = 2;                     // stream_lookup: streams in flight
  int batch = 256;                     // points per StreamLookup request
  int stream_requests = 64;            // requests per stream (then a new stream)
  int stream_window = 8;               // requests in flight per stream
  int getmap_concurrency = 4;          // per getmap scenario
  int dense_pairs = 2;                 // vertex-level pairs (both directions) in use
  int transfer_concurrency = 1;
  int transfer_channels = 4;
  bool transfer_self = false;  // transfer the largest shape onto itself
  int cycle_concurrency = 1;
  double open_loop_rate = 0;  // > 0: Poisson arrivals per second per scenario

  // Bounds.
  double warmup_seconds = 2;
  double duration_seconds = 10;
  int64_t max_requests = 0;       // measured operations in all; 0: no limit
  double swap_at_seconds = -1;    // into the measured phase; < 0: no swap
  double deadline_seconds = 120;  // per RPC

  bool verify = false;
  std::filesystem::path json;
  uint64_t seed = 1;

  bool Has(const std::string& scenario) const;
};

// Parses argv[1..]; fails naming the flag. `help` is set for --help.
absl::StatusOr<LoadOptions> ParseLoadOptions(const std::vector<std::string>& args,
                                             bool* help);

extern const char kLoadUsage[];

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_LOAD_OPTIONS_H_
