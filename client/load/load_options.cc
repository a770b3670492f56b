#include "load_options.h"

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/status_macros.h"
#include "command_line.h"
#include "loopback.h"
#include "server_process.h"

namespace cmaps::load {
namespace {

using cli::FlagSpec;
using cli::ParsedFlags;

const std::vector<FlagSpec>& Specs() {
  static const std::vector<FlagSpec> specs = {{"help", false},
                                              {"server", true},
                                              {"spawn-server", false},
                                              {"server-binary", true},
                                              {"data-dir", true},
                                              {"server-cpus", true},
                                              {"client-cpus", true},
                                              {"server-pid", true},
                                              {"tls-ca", true},
                                              {"server-worker-threads", true},
                                              {"collection", true},
                                              {"build", false},
                                              {"shapes", true},
                                              {"min-vertices", true},
                                              {"max-vertices", true},
                                              {"samples", true},
                                              {"scenario", true},
                                              {"clients", true},
                                              {"outstanding", true},
                                              {"lookup-points", true},
                                              {"streams", true},
                                              {"batch", true},
                                              {"stream-requests", true},
                                              {"stream-window", true},
                                              {"getmap-concurrency", true},
                                              {"dense-pairs", true},
                                              {"transfer-concurrency", true},
                                              {"transfer-channels", true},
                                              {"transfer-self", false},
                                              {"cycle-concurrency", true},
                                              {"open-loop-rate", true},
                                              {"warmup", true},
                                              {"duration", true},
                                              {"max-requests", true},
                                              {"swap-at", true},
                                              {"deadline", true},
                                              {"verify", false},
                                              {"json", true},
                                              {"seed", true}};
  return specs;
}

absl::Status ParseScenarios(const ParsedFlags& flags, LoadOptions& o) {
  const std::optional<std::string> list = flags.Get("scenario");
  if (!list) {
    o.scenarios.assign(std::begin(kScenarioNames), std::end(kScenarioNames));
    return absl::OkStatus();
  }
  for (const absl::string_view name : absl::StrSplit(*list, ',', absl::SkipEmpty())) {
    if (std::find(std::begin(kScenarioNames), std::end(kScenarioNames), name) ==
        std::end(kScenarioNames)) {
      return absl::InvalidArgumentError(absl::StrCat("--scenario: unknown '", name, "'"));
    }
    if (!o.Has(std::string(name))) o.scenarios.emplace_back(name);
  }
  if (o.scenarios.empty()) return absl::InvalidArgumentError("--scenario: none");
  return absl::OkStatus();
}

absl::Status ParseServer(const ParsedFlags& flags, LoadOptions& o) {
  o.spawn_server = flags.Has("spawn-server");
  o.server = flags.Get("server").value_or("");
  if (o.spawn_server == !o.server.empty()) {
    return absl::InvalidArgumentError(
        "give exactly one of --server ADDR, --spawn-server");
  }
  if (!o.server.empty()) CMAPS_RETURN_IF_ERROR(CheckLoopbackAddress(o.server));
  o.server_binary =
      flags.Get("server-binary").value_or((ExecutableDir() / "cmaps-server").string());
  o.data_dir = flags.Get("data-dir").value_or("");
  if (const auto cpus = flags.Get("server-cpus")) {
    CMAPS_ASSIGN_OR_RETURN(o.server_cpus, ParseCpuList(*cpus));
  }
  if (const auto cpus = flags.Get("client-cpus")) {
    CMAPS_ASSIGN_OR_RETURN(o.client_cpus, ParseCpuList(*cpus));
  }
  CMAPS_ASSIGN_OR_RETURN(o.server_worker_threads,
                         flags.GetInt("server-worker-threads", 0, 0, 64));
  CMAPS_ASSIGN_OR_RETURN(o.server_pid, flags.GetInt("server-pid", 0, 0, 1 << 30));
  o.tls_ca = flags.Get("tls-ca").value_or("");
  if (!o.tls_ca.empty() && o.spawn_server) {
    return absl::InvalidArgumentError("--tls-ca goes with --server (a TLS server)");
  }
  o.build = o.spawn_server || flags.Has("build");
  if (flags.Has("verify") && !o.spawn_server && o.data_dir.empty()) {
    return absl::InvalidArgumentError(
        "--verify with --server needs --data-dir (the server's, for its snapshots)");
  }
  return absl::OkStatus();
}

absl::Status ParseCollection(const ParsedFlags& flags, LoadOptions& o) {
  o.collection = flags.Get("collection").value_or(o.collection);
  CMAPS_ASSIGN_OR_RETURN(o.shapes, flags.GetInt("shapes", o.shapes, 2, 20));
  CMAPS_ASSIGN_OR_RETURN(o.min_vertices,
                         flags.GetInt("min-vertices", o.min_vertices, 200, 50000));
  CMAPS_ASSIGN_OR_RETURN(
      o.max_vertices,
      flags.GetInt("max-vertices", std::max(o.max_vertices, o.min_vertices),
                   o.min_vertices, 50000));
  CMAPS_ASSIGN_OR_RETURN(o.samples, flags.GetInt("samples", o.samples, 16, 8192));
  return absl::OkStatus();
}

absl::Status ParseLoad(const ParsedFlags& flags, LoadOptions& o) {
  CMAPS_ASSIGN_OR_RETURN(o.clients, flags.GetInt("clients", o.clients, 1, 256));
  CMAPS_ASSIGN_OR_RETURN(o.outstanding,
                         flags.GetInt("outstanding", o.outstanding, 0, 4096));
  CMAPS_ASSIGN_OR_RETURN(o.lookup_points,
                         flags.GetInt("lookup-points", o.lookup_points, 1, 1'000'000));
  CMAPS_ASSIGN_OR_RETURN(o.streams, flags.GetInt("streams", o.streams, 0, 1024));
  CMAPS_ASSIGN_OR_RETURN(o.batch, flags.GetInt("batch", o.batch, 1, 1'000'000));
  CMAPS_ASSIGN_OR_RETURN(o.stream_requests,
                         flags.GetInt("stream-requests", o.stream_requests, 1, 1 << 30));
  CMAPS_ASSIGN_OR_RETURN(o.stream_window,
                         flags.GetInt("stream-window", o.stream_window, 1, 1024));
  CMAPS_ASSIGN_OR_RETURN(
      o.getmap_concurrency,
      flags.GetInt("getmap-concurrency", o.getmap_concurrency, 0, 1024));
  CMAPS_ASSIGN_OR_RETURN(o.dense_pairs,
                         flags.GetInt("dense-pairs", o.dense_pairs, 1, 64));
  CMAPS_ASSIGN_OR_RETURN(
      o.transfer_concurrency,
      flags.GetInt("transfer-concurrency", o.transfer_concurrency, 0, 64));
  CMAPS_ASSIGN_OR_RETURN(o.transfer_channels,
                         flags.GetInt("transfer-channels", o.transfer_channels, 1, 8));
  o.transfer_self = flags.Has("transfer-self");
  CMAPS_ASSIGN_OR_RETURN(o.cycle_concurrency,
                         flags.GetInt("cycle-concurrency", o.cycle_concurrency, 0, 64));
  CMAPS_ASSIGN_OR_RETURN(o.open_loop_rate, flags.GetDouble("open-loop-rate", 0, 0, 1e7));
  return absl::OkStatus();
}

absl::Status ParseBounds(const ParsedFlags& flags, LoadOptions& o) {
  CMAPS_ASSIGN_OR_RETURN(o.warmup_seconds,
                         flags.GetDouble("warmup", o.warmup_seconds, 0, 3600));
  CMAPS_ASSIGN_OR_RETURN(o.duration_seconds,
                         flags.GetDouble("duration", o.duration_seconds, 0.1, 3600));
  CMAPS_ASSIGN_OR_RETURN(o.swap_at_seconds,
                         flags.GetDouble("swap-at", -1, -1, o.duration_seconds));
  CMAPS_ASSIGN_OR_RETURN(o.deadline_seconds,
                         flags.GetDouble("deadline", o.deadline_seconds, 1, 3600));
  if (const auto max = flags.Get("max-requests")) {
    if (!absl::SimpleAtoi(*max, &o.max_requests) || o.max_requests < 0) {
      return absl::InvalidArgumentError("--max-requests must be a count >= 0");
    }
  }
  if (const auto seed = flags.Get("seed")) {
    if (!absl::SimpleAtoi(*seed, &o.seed)) {
      return absl::InvalidArgumentError("--seed must be an integer");
    }
  }
  o.verify = flags.Has("verify");
  o.json = flags.Get("json").value_or("");
  return absl::OkStatus();
}

}  // namespace

bool LoadOptions::Has(const std::string& scenario) const {
  return std::find(scenarios.begin(), scenarios.end(), scenario) != scenarios.end();
}

absl::StatusOr<LoadOptions> ParseLoadOptions(const std::vector<std::string>& args,
                                             bool* help) {
  CMAPS_ASSIGN_OR_RETURN(const ParsedFlags flags, cli::ParseFlags(args, Specs()));
  *help = flags.Has("help");
  LoadOptions o;
  if (*help) return o;
  CMAPS_RETURN_IF_ERROR(ParseServer(flags, o));
  CMAPS_RETURN_IF_ERROR(ParseCollection(flags, o));
  CMAPS_RETURN_IF_ERROR(ParseScenarios(flags, o));
  CMAPS_RETURN_IF_ERROR(ParseLoad(flags, o));
  CMAPS_RETURN_IF_ERROR(ParseBounds(flags, o));
  if (o.swap_at_seconds >= 0 && !o.build) {
    return absl::InvalidArgumentError(
        "--swap-at rebuilds the collection: it needs --spawn-server or --build");
  }
  return o;
}

const char kLoadUsage[] = R"(cmaps-load: a load generator for cmaps-server (loopback only)

  cmaps-load (--server ADDR | --spawn-server) [flags]

Server
  --server ADDR            a running server: 127.0.0.0/8, localhost or [::1], with port
  --spawn-server           start cmaps-server on 127.0.0.1 port 0 over a temporary
                           data folder, build the collection, stop it at the end
  --server-binary PATH     default: cmaps-server beside cmaps-load
  --data-dir DIR           with --server: its data folder (needed by --verify)
  --server-cpus LIST       pin the spawned server (e.g. 0 or 0-1)
  --client-cpus LIST       pin this process
  --server-worker-threads N  the spawned server's --worker-threads
  --server-pid PID         with --server: the local server's pid, for its CPU and RSS
  --tls-ca FILE            with --server: TLS, trusting the PEM certificate(s) in FILE
Collection (generated figures, initial maps from ground truth)
  --collection NAME (load)  --build (implied by --spawn-server)  --shapes N (4)
  --min-vertices N (1500)  --max-vertices N (2500)  --samples M (128)
Scenarios
  --scenario LIST          comma-separated, default all: lookup, stream_lookup,
                           getmap_samples, getmap_vertices, transfer, cycle_stats
  --clients K (8)          channels (TCP connections); operations round-robin on them
  --outstanding N (16)     lookup: unary calls in flight; --lookup-points P (1)
  --streams S (2)          stream_lookup: streams in flight; --batch B (256) points per
                           request, --stream-requests R (64) per stream,
                           --stream-window W (8) requests in flight per stream
  --getmap-concurrency C (4)  GetMap calls in flight, per level
  --dense-pairs N (2)      vertex-level pairs used (shape k <-> k+1, both directions)
  --transfer-concurrency T (1)  --transfer-channels (4)  --transfer-self (the largest
                           shape onto itself: its dense map is the identity)
  --cycle-concurrency (1)  GetCycleStats calls in flight
  --open-loop-rate R       Poisson arrivals at R operations/s per scenario instead of a
                           closed loop; latency from the scheduled start
Bounds
  --warmup S (2)  --duration S (10)  --max-requests N (0: none)  --deadline S (120)
  --swap-at S              rebuild the collection S seconds into the measured phase
Checks and report
  --verify                 check every answer against the library on the snapshot of
                           the version it names; any mismatch is an error
  --json FILE              the report as JSON (the table goes to stdout)
  --seed N (1)
Exit code: 0 when no error (failed status, wrong answer, missing chunk, mixed versions,
failed swap), 1 otherwise, 2 on a usage error.
)";

}  // namespace cmaps::load
