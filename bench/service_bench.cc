// Service figures on the built-in default collection, server in this process on
// 127.0.0.1 (ephemeral port): the build over RPC from the meshes alone (upload,
// progress, commit), a dense GetMap of the largest pair (first request and cached),
// sample-level GetMap and lookup throughput, and the process's RSS with the collection
// loaded. Prints one figure per line. Usage: service_bench [--shapes 12]
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "bench_flags.h"
#include "cmaps/collection/default_collection.h"
#include "cmaps/v1/collections.grpc.pb.h"
#include "cmaps/v1/maps.grpc.pb.h"
#include "cmaps_server.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

long RssKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Uploads every mesh of `dir` (1 MiB chunks) and waits for the job; returns the
// final event.
cmaps::v1::BuildEvent Build(cmaps::v1::Collections::Stub& stub, const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".off") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    files.emplace_back(entry.path().filename().string(), bytes.str());
  }
  cmaps::v1::BuildUpload header;
  header.mutable_header()->set_collection("demo");
  for (const auto& [name, bytes] : files) {
    auto* file = header.mutable_header()->add_files();
    file->set_name(name);
    file->set_kind(cmaps::v1::FILE_KIND_MESH);
    file->set_size(bytes.size());
  }
  cmaps::v1::BuildJob job;
  grpc::ClientContext upload;
  auto writer = stub.BuildCollection(&upload, &job);
  writer->Write(header);
  for (size_t f = 0; f < files.size(); ++f) {
    for (size_t offset = 0; offset < files[f].second.size(); offset += 1 << 20) {
      cmaps::v1::BuildUpload chunk;
      chunk.mutable_chunk()->set_file(static_cast<uint32_t>(f));
      chunk.mutable_chunk()->set_offset(offset);
      chunk.mutable_chunk()->set_data(files[f].second.substr(offset, 1 << 20));
      writer->Write(chunk);
    }
  }
  writer->WritesDone();
  if (!writer->Finish().ok()) return {};
  grpc::ClientContext watch_context;
  cmaps::v1::WatchBuildRequest watch;
  watch.set_job_id(job.job_id());
  auto reader = stub.WatchBuild(&watch_context, watch);
  cmaps::v1::BuildEvent event, last;
  while (reader->Read(&event)) last = event;
  reader->Finish();
  return last;
}

// Seconds to read one whole map.
double ReadMap(cmaps::v1::Maps::Stub& stub, const std::string& source,
               const std::string& target, cmaps::v1::MapLevel level, size_t* rows) {
  const Clock::time_point start = Clock::now();
  grpc::ClientContext context;
  cmaps::v1::GetMapRequest request;
  request.mutable_ref()->set_collection("demo");
  request.set_source(source);
  request.set_target(target);
  request.set_level(level);
  auto reader = stub.GetMap(&context, request);
  cmaps::v1::MapChunk chunk;
  *rows = 0;
  while (reader->Read(&chunk)) *rows += chunk.target_vertices_size();
  reader->Finish();
  return Seconds(start);
}

}  // namespace

int main(int argc, char** argv) {
  constexpr char kProgram[] = "service_bench";
  const std::optional<cmaps::cli::ParsedFlags> flags =
      cmaps::bench::ParseBenchFlags(kProgram, argc, argv, {{"shapes", true}});
  int shapes = 12;
  if (!flags || !cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, 1000, &shapes)) {
    return 2;
  }
  const fs::path root =
      fs::temp_directory_path() / ("service_bench_" + std::to_string(getpid()));
  fs::remove_all(root);
  cmaps::DefaultCollectionOptions options;
  options.num_shapes = shapes;
  const auto collection = cmaps::GenerateDefaultCollection(options);
  if (!collection.ok() || !cmaps::WriteCollection(*collection, root / "shapes").ok()) {
    std::fprintf(stderr, "cannot generate the collection\n");
    return 1;
  }
  cmaps::server::ServerOptions server_options;
  server_options.listen = "127.0.0.1:0";
  server_options.data_dir = root / "data";
  auto server = cmaps::server::CmapsServer::Start(server_options);
  if (!server.ok()) return 1;
  (*server)->WaitUntilLoaded();
  std::printf("rss_idle_empty_mb %.1f\n", RssKb() / 1024.0);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                     grpc::InsecureChannelCredentials());
  auto collections = cmaps::v1::Collections::NewStub(channel);
  auto maps = cmaps::v1::Maps::NewStub(channel);

  Clock::time_point start = Clock::now();
  const cmaps::v1::BuildEvent built = Build(*collections, root / "shapes");
  std::printf("build_over_rpc_seconds %.2f (%d shapes, state %d)\n", Seconds(start),
              shapes, built.state());
  std::printf("rss_loaded_mb %.1f\n", RssKb() / 1024.0);

  // The largest pair by vertex count.
  std::vector<std::pair<int, std::string>> sizes;
  for (const auto& mesh : collection->meshes)
    sizes.emplace_back(mesh.num_vertices(), mesh.name);
  std::sort(sizes.rbegin(), sizes.rend());
  size_t rows = 0;
  const double first = ReadMap(*maps, sizes[0].second, sizes[1].second,
                               cmaps::v1::MAP_LEVEL_VERTICES, &rows);
  const double cached = ReadMap(*maps, sizes[0].second, sizes[1].second,
                                cmaps::v1::MAP_LEVEL_VERTICES, &rows);
  std::printf("dense_getmap_first_ms %.1f (%zu rows, %d -> %d vertices)\n", first * 1e3,
              rows, sizes[0].first, sizes[1].first);
  std::printf("dense_getmap_cached_ms %.2f (%.1f M vertex images/s)\n", cached * 1e3,
              rows / cached / 1e6);
  start = Clock::now();
  size_t sample_rows = 0;
  for (int k = 0; k < 200; ++k) {
    ReadMap(*maps, sizes[k % 4].second, sizes[4 + k % 4].second,
            cmaps::v1::MAP_LEVEL_SAMPLES, &rows);
    sample_rows += rows;
  }
  std::printf(
      "sample_getmap_per_s %.0f (%.2f M correspondences/s, one stream at a time)\n",
      200 / Seconds(start), sample_rows / Seconds(start) / 1e6);
  std::printf("rss_after_queries_mb %.1f\n", RssKb() / 1024.0);
  (*server)->Shutdown(std::chrono::milliseconds(1000));
  fs::remove_all(root);
  return built.state() == cmaps::v1::JOB_STATE_SUCCEEDED ? 0 : 1;
}
