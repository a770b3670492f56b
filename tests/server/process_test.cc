// cmaps-server as a process: SIGTERM drains in-flight streams and exits 0; kill -9 in
// the middle of a build leaves the previous version serving and nothing half-written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "server_fixture.h"

namespace cmaps::testing_server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A cmaps-server child process on 127.0.0.1, port chosen by the kernel.
class ServerProcess {
 public:
  ServerProcess(const fs::path& data_dir, double grace_seconds) {
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      const std::string data = "--data-dir=" + data_dir.string();
      const std::string grace = "--grace-seconds=" + std::to_string(grace_seconds);
      execl(CMAPS_SERVER_BINARY, CMAPS_SERVER_BINARY, "--listen=127.0.0.1:0",
            data.c_str(), grace.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    FILE* stream = fdopen(out[0], "r");
    char line[128] = {};
    if (stream != nullptr && fgets(line, sizeof line, stream) != nullptr) {
      std::sscanf(line, "port %d", &port_);
    }
    if (stream != nullptr) fclose(stream);
    EXPECT_GT(port_, 0) << "the server printed no port";
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      Wait();
    }
  }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  void Signal(int number) const {
    if (pid_ > 0) kill(pid_, number);
  }
  // The exit status (-1 when killed by a signal).
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

bool WaitServing(Stubs& stubs) {
  auto health = grpc::health::v1::Health::NewStub(stubs.channel);
  for (int attempt = 0; attempt < 200; ++attempt) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(1));
    grpc::health::v1::HealthCheckResponse response;
    if (health->Check(&context, {}, &response).ok() &&
        response.status() == grpc::health::v1::HealthCheckResponse::SERVING) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::vector<std::string> FilesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  return files;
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
  ServerProcess server(root_ / "data", 10.0);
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

TEST_F(ServerProcessTest, KillNineDuringABuildKeepsThePreviousVersion) {
  std::string job_id;
  {
    ServerProcess server(root_ / "data", 1.0);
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
  ServerProcess server(root_ / "data", 1.0);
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
