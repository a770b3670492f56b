// cmaps-server as a process: SIGTERM drains in-flight streams and exits 0; kill -9 in
// the middle of a build leaves the previous version serving and nothing half-written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "server_child.h"
#include "server_fixture.h"
#include "testing/sanitizers.h"

namespace cmaps::testing_server {
namespace {

// What slow readers may add to the server's RSS: 64 MiB (issue 9). Under ASan, freed
// blocks wait in its quarantine (256 MiB by default) before their pages are reused,
// so RSS counts up to that much memory that is no longer held.
// (The server binary is built with the same sanitizer as this test.)
constexpr int64_t kAllowedGrowth = int64_t{64 + (test::kAddressSanitizer ? 256 : 0)}
                                   << 20;

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The resident set of process `pid` in bytes (VmRSS of /proc/PID/status), 0 if unknown.
int64_t ResidentBytes(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return 0;
}

class ServerProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("process_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    collection_ = MakeTestCollection(root_ / "shapes", 4);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
  TestCollection collection_;
};

TEST_F(ServerProcessTest, SigtermLetsARunningStreamFinishThenExitsZero) {
  ServerProcess server(CMAPS_SERVER_BINARY, root_ / "data", 10.0);
  Stubs stubs(server.address());
  ASSERT_TRUE(WaitServing(stubs));
  ASSERT_EQ(BuildOverRpc(stubs, "c", collection_.files).final.state(),
            v1::JOB_STATE_SUCCEEDED);
  v1::GetMapsRequest request;
  *request.mutable_ref() = Ref("c");
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  auto context = Context();
  auto reader = stubs.maps->GetMaps(context.get(), request);
  v1::MapChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  server.Signal(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a slow reader
  int chunks = 1;
  while (reader->Read(&chunk)) ++chunks;
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(chunks, 12);  // 4 x 3 pairs
  EXPECT_EQ(server.Wait(), 0);
}

// Slow readers (one message a second) of every streaming kind the server writes big
// answers on: whole-map streams of dense maps, and StreamLookup fed requests of 30k
// points as fast as the transport takes them. One write in flight per stream, a
// bounded answer queue and HTTP/2 flow control keep the server's resident set within
// 64 MiB of where it started, whatever the client has not read yet.
TEST_F(ServerProcessTest, SlowReadersDoNotGrowTheServersMemory) {
  ServerProcess server(CMAPS_SERVER_BINARY, root_ / "data", 1.0);
  Stubs stubs(server.address());
  ASSERT_TRUE(WaitServing(stubs));
  ASSERT_EQ(BuildOverRpc(stubs, "c", collection_.files).final.state(),
            v1::JOB_STATE_SUCCEEDED);
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(-1);  // no limit of the client's own in the way
  auto channel = grpc::CreateCustomChannel(server.address(),
                                           grpc::InsecureChannelCredentials(), arguments);
  auto maps = v1::Maps::NewStub(channel);
  v1::GetMapsRequest all_dense;
  *all_dense.mutable_ref() = Ref("c");
  all_dense.set_level(v1::MAP_LEVEL_VERTICES);
  v1::LookupPointsRequest lookup;
  *lookup.mutable_ref() = Ref("c");
  lookup.set_source("figure_00");
  lookup.set_target("figure_01");
  std::mt19937 random(3);
  // 30k points: about 0.7 MB an answer, near the 1 MiB bound of a streamed message.
  for (int k = 0; k < 30'000; ++k) lookup.add_vertices(static_cast<int>(random() % 400));
  {  // warm up: the dense maps cached, one lookup answered, then the baseline
    auto context = Context();
    auto reader = maps->GetMaps(context.get(), all_dense);
    v1::MapChunk chunk;
    while (reader->Read(&chunk)) {
    }
    ASSERT_TRUE(reader->Finish().ok());
    v1::LookupPointsResponse response;
    ASSERT_TRUE(maps->LookupPoints(Context().get(), lookup, &response).ok());
  }
  const int64_t baseline = ResidentBytes(server.pid());
  ASSERT_GT(baseline, 0);

  constexpr int kMapStreams = 8;
  std::vector<std::unique_ptr<grpc::ClientContext>> map_contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::MapChunk>>> map_readers;
  for (int k = 0; k < kMapStreams; ++k) {
    map_contexts.push_back(Context());
    map_readers.push_back(maps->GetMaps(map_contexts.back().get(), all_dense));
  }
  auto lookup_context = Context();
  auto lookups = maps->StreamLookup(lookup_context.get());
  std::atomic<int> written{0};
  std::thread writer([&] {  // as fast as flow control lets it; bounded in count
    v1::LookupPointsRequest request = lookup;
    for (int k = 0; k < 400; ++k) {
      request.set_request_id(k);
      if (!lookups->Write(request)) return;
      ++written;
    }
  });
  int64_t largest = baseline;
  int read = 0;
  for (int second = 0; second < 12; ++second) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    largest = std::max(largest, ResidentBytes(server.pid()));
    v1::StreamLookupResponse answer;
    if (lookups->Read(&answer)) {
      EXPECT_EQ(answer.request_id(), static_cast<uint64_t>(read));
      EXPECT_EQ(answer.response().images_size(), 30'000) << answer.status().message();
      ++read;
    }
    v1::MapChunk chunk;
    for (auto& reader : map_readers) reader->Read(&chunk);
  }
  largest = std::max(largest, ResidentBytes(server.pid()));
  lookup_context->TryCancel();
  for (auto& context : map_contexts) context->TryCancel();
  writer.join();
  EXPECT_EQ(read, 12);
  // The client got many more requests in than it read answers: the server held them
  // back, it did not queue their answers.
  std::fprintf(stderr,
               "slow readers: %d lookup requests written, %d answers read; "
               "server RSS %.1f MiB at the start, at most %.1f MiB\n",
               written.load(), read, baseline / 1048576.0, largest / 1048576.0);
  EXPECT_LT(largest - baseline, kAllowedGrowth);
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST_F(ServerProcessTest, KillNineDuringABuildKeepsThePreviousVersion) {
  std::string job_id;
  {
    ServerProcess server(CMAPS_SERVER_BINARY, root_ / "data", 1.0);
    Stubs stubs(server.address());
    ASSERT_TRUE(WaitServing(stubs));
    ASSERT_EQ(BuildOverRpc(stubs, "c", collection_.files).final.state(),
              v1::JOB_STATE_SUCCEEDED);
    // Version 2 from the meshes alone (the slow matcher), killed while it runs.
    v1::BuildJob job;
    auto context = Context();
    auto writer = stubs.collections->BuildCollection(context.get(), &job);
    const std::vector<UploadFile> meshes(collection_.files.begin(),
                                         collection_.files.end() - 1);
    for (const auto& message : UploadMessages("c", meshes, 48)) writer->Write(message);
    writer->WritesDone();
    ASSERT_TRUE(writer->Finish().ok());
    job_id = job.job_id();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    server.Signal(SIGKILL);
    EXPECT_EQ(server.Wait(), -1);
  }
  ServerProcess server(CMAPS_SERVER_BINARY, root_ / "data", 1.0);
  Stubs stubs(server.address());
  ASSERT_TRUE(WaitServing(stubs));
  v1::GetCollectionRequest get;
  *get.mutable_ref() = Ref("c");
  v1::CollectionInfo info;
  ASSERT_TRUE(stubs.collections->GetCollection(Context().get(), get, &info).ok());
  EXPECT_EQ(info.current_version(), 1u);
  // The interrupted job is reported as failed, and nothing half-written remains.
  v1::WatchBuildRequest watch;
  watch.set_job_id(job_id);
  auto context = Context();
  auto reader = stubs.collections->WatchBuild(context.get(), watch);
  v1::BuildEvent event;
  ASSERT_TRUE(reader->Read(&event));
  EXPECT_EQ(event.state(), v1::JOB_STATE_FAILED);
  EXPECT_THAT(event.error().message(), HasSubstr("interrupted"));
  for (const std::string& file : FilesUnder(root_ / "data")) {
    EXPECT_THAT(file, ::testing::Not(HasSubstr(".tmp-")));
  }
  EXPECT_THAT(FilesUnder(root_ / "data/collections"),
              ::testing::ElementsAre("v00000001.cmaps"));
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

}  // namespace
}  // namespace cmaps::testing_server
