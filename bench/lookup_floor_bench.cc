// Point lookups of one snapshot three ways, in one run and on the same random queries
// (issue 11): the floor (a dense table of every answer, precomputed), in-process
// through the query index (what the server does per point: the vertex's sample, eq 15
// over the base points, the image's vertex), and over gRPC to a server in this process
// on 127.0.0.1 (unary LookupPoints of 1 point, sequential; and of 256 points). Every
// gRPC answer is compared with the floor's. Prints ns per lookup and the two
// ratios. Usage:
//   lookup_floor_bench [--snapshot build/demo/collection.cmaps] [--queries 200000]
//                      [--calls 20000] [--repetitions 5] [--help]
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "bench_flags.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/v1/maps.grpc.pb.h"
#include "cmaps_server.h"
#include "command_line.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr char kProgram[] = "lookup_floor_bench";
constexpr char kUsage[] =
    "usage: lookup_floor_bench [options]\n"
    "  --snapshot FILE     the snapshot to serve (build/demo/collection.cmaps)\n"
    "  --queries N         random point queries, in [1000, 2^26] (200000)\n"
    "  --calls N           of them sent one per unary call, in [256, 2^24] (20000)\n"
    "  --repetitions R     timed runs, the median reported, in [1, 100] (5)\n";

struct Query {
  int source = 0;
  int vertex = 0;
  int target = 0;
};

// The floor: answers[offset(i, j) + v] = phi_ij's image vertex of source vertex v.
struct AnswerTable {
  int num_shapes = 0;
  std::vector<size_t> pair_offsets;  // n * n + 1
  std::vector<int> answers;
  int At(const Query& q) const {
    return answers[pair_offsets[static_cast<size_t>(q.source) * num_shapes + q.target] +
                   q.vertex];
  }
};

// What the server's LookupPoints does for one vertex (server/point_lookup.cc).
int InProcessLookup(const cmaps::BuiltCollection& c, const Query& q) {
  const cmaps::Shape& source = c.shapes[q.source];
  const int sample = source.vertex_to_sample[q.vertex];
  float distance;
  const int image = c.maps->network.index().Image(q.source, sample, q.target, &distance);
  return image == cmaps::kUnmapped ? -1 : c.shapes[q.target].samples[image];
}

AnswerTable BuildTable(const cmaps::BuiltCollection& c) {
  AnswerTable table;
  const int n = static_cast<int>(c.shapes.size());
  table.num_shapes = n;
  table.pair_offsets.push_back(0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int vertices = c.shapes[i].mesh.num_vertices();
      for (int v = 0; v < vertices; ++v) {
        table.answers.push_back(InProcessLookup(c, {i, v, j}));
      }
      table.pair_offsets.push_back(table.answers.size());
    }
  }
  return table;
}

std::vector<Query> RandomQueries(const cmaps::BuiltCollection& c, int count) {
  std::mt19937_64 rng(7);
  const int n = static_cast<int>(c.shapes.size());
  std::vector<Query> queries(count);
  for (Query& q : queries) {
    q.source = static_cast<int>(rng() % n);
    q.target = static_cast<int>((q.source + 1 + rng() % (n - 1)) % n);
    q.vertex = static_cast<int>(rng() % c.shapes[q.source].mesh.num_vertices());
  }
  return queries;
}

// Median over `repetitions` of the ns per query of `run`.
template <typename Run>
double MedianNs(int repetitions, size_t count, Run run) {
  std::vector<double> ns;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    run();
    ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
                 static_cast<double>(count));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

struct LocalServer {
  std::unique_ptr<cmaps::server::CmapsServer> server;
  fs::path data_dir;
  ~LocalServer() {
    if (server) server->Shutdown(std::chrono::milliseconds(100));
    std::error_code ignored;
    fs::remove_all(data_dir, ignored);
  }
};

// A data folder holding the snapshot as version 1 of collection "bench", served on an
// ephemeral loopback port.
absl::StatusOr<std::unique_ptr<LocalServer>> StartServer(const fs::path& snapshot) {
  auto local = std::make_unique<LocalServer>();
  local->data_dir =
      fs::temp_directory_path() / ("cmaps-lookup-floor-" + std::to_string(::getpid()));
  fs::create_directories(local->data_dir / "collections" / "bench");
  fs::copy_file(snapshot, local->data_dir / "collections" / "bench" / "v00000001.cmaps");
  cmaps::server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.data_dir = local->data_dir;
  absl::StatusOr<std::unique_ptr<cmaps::server::CmapsServer>> server =
      cmaps::server::CmapsServer::Start(options);
  if (!server.ok()) return server.status();
  local->server = *std::move(server);
  local->server->WaitUntilLoaded();
  return local;
}

// `batch` queries per LookupPoints call, one call at a time; returns mismatches.
size_t GrpcLookups(cmaps::v1::Maps::Stub& stub, const cmaps::BuiltCollection& c,
                   const AnswerTable& table, const std::vector<Query>& queries,
                   size_t batch) {
  size_t mismatches = 0;
  for (size_t start = 0; start + batch <= queries.size(); start += batch) {
    cmaps::v1::LookupPointsRequest request;
    request.mutable_ref()->set_collection("bench");
    const Query& first = queries[start];
    request.set_source(c.shapes[first.source].name);
    request.set_target(c.shapes[first.target].name);
    for (size_t k = 0; k < batch; ++k) {
      // A batch is one pair: every query of it takes the first query's pair.
      request.add_vertices(queries[start + k].vertex %
                           c.shapes[first.source].mesh.num_vertices());
    }
    cmaps::v1::LookupPointsResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub.LookupPoints(&context, request, &response);
    if (!status.ok()) return queries.size();
    for (size_t k = 0; k < batch; ++k) {
      const Query q{first.source, request.vertices(static_cast<int>(k)), first.target};
      mismatches += response.images(static_cast<int>(k)).target_vertex() != table.At(q);
    }
  }
  return mismatches;
}

struct Flags {
  fs::path snapshot = "build/demo/collection.cmaps";
  int num_queries = 200000;
  int num_calls = 20000;
  int repetitions = 5;
};

int Run(const Flags& flags) {
  const fs::path& snapshot = flags.snapshot;
  absl::StatusOr<cmaps::SnapshotFile> file = cmaps::SnapshotFile::Read(snapshot);
  if (!file.ok())
    return std::fprintf(stderr, "%s\n", file.status().ToString().c_str()), 1;
  absl::StatusOr<cmaps::BuiltCollection> c = cmaps::FromSnapshot(*file);
  if (!c.ok() || !c->maps) {
    std::fprintf(stderr, "%s: no network in the snapshot\n", snapshot.c_str());
    return 1;
  }
  const AnswerTable table = BuildTable(*c);
  const std::vector<Query> queries = RandomQueries(*c, flags.num_queries);

  long checksum = 0;
  const double floor_ns = MedianNs(flags.repetitions, queries.size(), [&] {
    for (const Query& q : queries) checksum += table.At(q);
  });
  const double index_ns = MedianNs(flags.repetitions, queries.size(), [&] {
    for (const Query& q : queries) checksum += InProcessLookup(*c, q);
  });

  absl::StatusOr<std::unique_ptr<LocalServer>> local = StartServer(snapshot);
  if (!local.ok())
    return std::fprintf(stderr, "%s\n", local.status().ToString().c_str()), 1;
  auto channel =
      grpc::CreateChannel("127.0.0.1:" + std::to_string((*local)->server->port()),
                          grpc::InsecureChannelCredentials());
  auto stub = cmaps::v1::Maps::NewStub(channel);
  const std::vector<Query> calls(
      queries.begin(),
      queries.begin() + std::min<size_t>(flags.num_calls, queries.size()));
  GrpcLookups(*stub, *c, table, {calls.begin(), calls.begin() + 256}, 1);  // warm-up
  size_t grpc_mismatches = 0;
  const double unary_ns = MedianNs(flags.repetitions, calls.size(), [&] {
    grpc_mismatches += GrpcLookups(*stub, *c, table, calls, 1);
  });
  const double batch_ns = MedianNs(flags.repetitions, queries.size(), [&] {
    grpc_mismatches += GrpcLookups(*stub, *c, table, queries, 256);
  });

  std::printf("snapshot: %s (%zu shapes, %zu answers in the floor table)\n",
              snapshot.c_str(), c->shapes.size(), table.answers.size());
  std::printf("floor: dense table read          %10.1f ns/lookup (checksum %ld)\n",
              floor_ns, checksum % 1000);
  std::printf("in-process: query index          %10.1f ns/lookup  %.2fx the floor\n",
              index_ns, index_ns / floor_ns);
  std::printf("gRPC unary, 1 point per call     %10.1f ns/lookup  %.1fx in-process\n",
              unary_ns, unary_ns / index_ns);
  std::printf("gRPC unary, 256 points per call  %10.1f ns/lookup  %.1fx in-process\n",
              batch_ns, batch_ns / index_ns);
  std::printf("gRPC answers that differ from the floor's: %zu\n", grpc_mismatches);
  return grpc_mismatches == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<cmaps::cli::ParsedFlags> parsed =
      cmaps::bench::ParseBenchFlags(kProgram, argc, argv,
                                    {{"help", false},
                                     {"snapshot", true},
                                     {"queries", true},
                                     {"calls", true},
                                     {"repetitions", true}});
  if (!parsed) return 2;
  if (parsed->Has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  Flags flags;
  if (parsed->Has("snapshot")) flags.snapshot = *parsed->Get("snapshot");
  const bool ok =
      cmaps::bench::ReadInt(kProgram, *parsed, "queries", 1000, 1 << 26,
                            &flags.num_queries) &&
      cmaps::bench::ReadInt(kProgram, *parsed, "calls", 256, 1 << 24, &flags.num_calls) &&
      cmaps::bench::ReadInt(kProgram, *parsed, "repetitions", 1, 100, &flags.repetitions);
  if (!ok) return 2;
  return Run(flags);
}
