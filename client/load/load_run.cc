#include "load_run.h"

#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/v1/collections.grpc.pb.h"
#include "collection_upload.h"
#include "driver.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "report.h"
#include "server_process.h"
#include "tls_credentials.h"

namespace cmaps::load {
namespace {

namespace fs = std::filesystem;

// A progress line on stderr, with the seconds since the start.
void Progress(const std::string& what) {
  static const auto start = std::chrono::steady_clock::now();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "cmaps-load [%6.1f s] %s\n", seconds, what.c_str());
}

// The server, its address and (when spawned) its process.
struct Server {
  std::unique_ptr<ServerProcess> process;
  std::string address;
  fs::path data_dir;
};

absl::StatusOr<fs::path> MakeTempRoot() {
  std::string pattern = (fs::temp_directory_path() / "cmaps-load-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) return absl::InternalError("mkdtemp failed");
  return fs::path(pattern);
}

absl::StatusOr<Server> StartServer(const LoadOptions& options, const fs::path& root) {
  Server server;
  if (!options.spawn_server) {
    server.address = options.server;
    server.data_dir = options.data_dir;
    return server;
  }
  SpawnOptions spawn;
  spawn.binary = options.server_binary;
  spawn.data_dir = root / "data";
  spawn.log_file = root / "server.log";
  spawn.cpus = options.server_cpus;
  if (options.server_worker_threads > 0) {
    spawn.extra_flags.push_back(
        absl::StrCat("--worker-threads=", options.server_worker_threads));
  }
  CMAPS_ASSIGN_OR_RETURN(server.process, ServerProcess::Spawn(spawn));
  server.address = server.process->address();
  server.data_dir = spawn.data_dir;
  return server;
}

absl::Status WaitServing(const std::shared_ptr<grpc::Channel>& channel) {
  auto health = grpc::health::v1::Health::NewStub(channel);
  for (int attempt = 0; attempt < 600; ++attempt) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(1));
    grpc::health::v1::HealthCheckResponse response;
    if (health->Check(&context, {}, &response).ok() &&
        response.status() == grpc::health::v1::HealthCheckResponse::SERVING) {
      return absl::OkStatus();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return absl::UnavailableError("the server never turned SERVING");
}

absl::StatusOr<Target> DescribeCollection(v1::Collections::Stub& stub,
                                          const LoadOptions& options) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::GetCollectionRequest request;
  request.mutable_ref()->set_collection(options.collection);
  v1::CollectionInfo info;
  const grpc::Status status = stub.GetCollection(&context, request, &info);
  if (!status.ok()) {
    return absl::NotFoundError(
        absl::StrCat("GetCollection ", options.collection, ": ", status.error_message()));
  }
  Target target;
  target.collection = options.collection;
  target.version = info.version();
  for (const v1::ShapeInfo& shape : info.shapes()) {
    if (!target.vertices.empty() &&
        shape.num_vertices() > target.vertices[target.largest]) {
      target.largest = static_cast<int>(target.vertices.size());
    }
    target.shapes.push_back(shape.name());
    target.vertices.push_back(shape.num_vertices());
  }
  const int n = static_cast<int>(target.shapes.size());
  if (n < 2)
    return absl::FailedPreconditionError("the collection has fewer than 2 shapes");
  for (int k = 0; k < options.dense_pairs && k + 1 < n; ++k) {
    target.dense_pairs.emplace_back(k, k + 1);
    target.dense_pairs.emplace_back(k + 1, k);
  }
  return target;
}

// The first dense request of a pair computes spectra (seconds): done here, before the
// clock runs, for every pair the scenarios use.
absl::Status PrimeDenseMaps(const LoadContext& context) {
  const LoadOptions& options = *context.options;
  const bool transfer_pairs = options.Has("transfer") && !options.transfer_self;
  if (!options.Has("getmap_vertices") && !transfer_pairs) return absl::OkStatus();
  for (const auto& [i, j] : context.target.dense_pairs) {
    auto call = context.NewContext();
    v1::GetMapRequest request;
    request.mutable_ref()->set_collection(context.target.collection);
    request.set_source(context.target.shapes[i]);
    request.set_target(context.target.shapes[j]);
    request.set_level(v1::MAP_LEVEL_VERTICES);
    auto reader = context.clients[0]->maps->GetMap(call.get(), request);
    v1::MapChunk chunk;
    while (reader->Read(&chunk)) {
    }
    const grpc::Status status = reader->Finish();
    if (!status.ok()) {
      return absl::UnavailableError(absl::StrCat("priming the dense map ", i, " -> ", j,
                                                 ": ", status.error_message()));
    }
  }
  return absl::OkStatus();
}

// Runs the scenarios against a served collection and reports; returns the exit code.
int Measure(const LoadOptions& options, LoadContext& context, Server& server,
            const Driver::Swap& swap) {
  Progress("priming the dense maps");
  if (absl::Status primed = PrimeDenseMaps(context); !primed.ok()) {
    std::fprintf(stderr, "cmaps-load: %s\n", std::string(primed.message()).c_str());
    return 1;
  }
  std::vector<std::unique_ptr<Scenario>> owned;
  std::vector<Scenario*> scenarios;
  const pid_t pid = server.process ? server.process->pid() : options.server_pid;
  // Static: callbacks that outlive an undrained run may still read it.
  static std::atomic<Phase> phase{Phase::kWarmup};
  for (const std::string& name : options.scenarios) {
    owned.push_back(MakeScenario(name, context, &phase));
    scenarios.push_back(owned.back().get());
  }
  auto driver = std::make_unique<Driver>(options, scenarios, &phase, pid, swap);
  Report report;
  Progress(absl::StrCat("running ", options.scenarios.size(), " scenarios"));
  report.run = driver->Run();
  if (context.digests != nullptr) {
    Progress("checking the maps received against the library's");
    report.maps_verified = context.digests->Check(*context.reference);
    report.verified = true;
  }
  for (Scenario* scenario : scenarios)
    report.scenarios.push_back(scenario->stats().Totals());
  PrintTable(report, stdout);
  std::fflush(stdout);
  if (!options.json.empty()) {
    if (absl::Status written = WriteJson(report, options, options.json); !written.ok()) {
      std::fprintf(stderr, "cmaps-load: %s\n", std::string(written.message()).c_str());
    }
  }
  const int code = report.errors() == 0 ? 0 : 1;
  if (!report.run.drained) {
    // Callbacks may still come: leave without destroying what they use.
    if (server.process) server.process->Stop(1);
    std::_Exit(code);
  }
  return code;
}

}  // namespace

int RunLoad(const LoadOptions& options) {
  if (!options.client_cpus.empty()) {
    if (absl::Status pinned = PinToCpus(options.client_cpus); !pinned.ok()) {
      std::fprintf(stderr, "cmaps-load: %s\n", std::string(pinned.message()).c_str());
      return 2;
    }
  }
  const absl::StatusOr<fs::path> root = MakeTempRoot();
  absl::StatusOr<Server> server =
      root.ok() ? StartServer(options, *root) : absl::StatusOr<Server>(root.status());
  const auto fail = [&](const absl::Status& status) {
    std::fprintf(stderr, "cmaps-load: %s\n", std::string(status.message()).c_str());
    if (server.ok() && server->process) server->process->Stop();
    if (root.ok()) fs::remove_all(*root);
    return 1;
  };
  if (!server.ok()) return fail(server.status());
  const absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      ChannelCredentials(options.tls_ca);
  if (!credentials.ok()) return fail(credentials.status());
  auto channel = grpc::CreateChannel(server->address, *credentials);
  auto collections = v1::Collections::NewStub(channel);
  Progress(absl::StrCat("server at ", server->address));
  if (absl::Status serving = WaitServing(channel); !serving.ok()) return fail(serving);
  GeneratedFiles files;
  if (options.build) {
    Progress("generating the collection");
    absl::StatusOr<GeneratedFiles> generated = GenerateCollectionFiles(
        {options.shapes, options.min_vertices, options.max_vertices}, *root / "shapes");
    if (!generated.ok()) return fail(generated.status());
    files = *std::move(generated);
    Progress("building it over RPC");
    absl::StatusOr<uint64_t> built =
        BuildOverRpc(*collections, options.collection, files, options.samples);
    if (!built.ok()) return fail(built.status());
  }
  LoadContext context;
  context.options = &options;
  absl::StatusOr<Target> target = DescribeCollection(*collections, options);
  if (!target.ok()) return fail(target.status());
  context.target = *std::move(target);
  for (int k = 0; k < options.clients; ++k) {
    context.clients.push_back(std::make_unique<Client>(server->address, k, *credentials));
  }
  std::unique_ptr<Reference> reference;
  std::unique_ptr<MapDigests> digests;
  if (options.verify) {
    reference = std::make_unique<Reference>(server->data_dir, options.collection);
    digests = std::make_unique<MapDigests>();
    context.reference = reference.get();
    context.digests = digests.get();
    // Loaded now, not in a gRPC callback at the first answer (a snapshot without dense
    // data would have it computed there, for seconds).
    Progress("loading the reference from the snapshot");
    absl::StatusOr<VersionReference*> loaded = reference->Get(context.target.version);
    if (!loaded.ok()) return fail(loaded.status());
  }
  const Driver::Swap swap = [&] {
    return BuildOverRpc(*collections, options.collection, files, options.samples);
  };
  const int code = Measure(options, context, *server, swap);
  Progress("stopping");
  if (server->process) server->process->Stop();
  fs::remove_all(*root);
  return code;
}

}  // namespace cmaps::load
