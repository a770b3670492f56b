#include "server_child.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"

namespace cmaps::testing_server {

namespace fs = std::filesystem;

ServerProcess::ServerProcess(const std::string& binary, const fs::path& data_dir,
                             double grace_seconds) {
  int out[2];
  EXPECT_EQ(pipe(out), 0);
  pid_ = fork();
  if (pid_ == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    const std::string data = "--data-dir=" + data_dir.string();
    const std::string grace = "--grace-seconds=" + std::to_string(grace_seconds);
    execl(binary.c_str(), binary.c_str(), "--listen=127.0.0.1:0", data.c_str(),
          grace.c_str(), static_cast<char*>(nullptr));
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

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    Wait();
  }
}

void ServerProcess::Signal(int number) const {
  if (pid_ > 0) kill(pid_, number);
}

int ServerProcess::Wait() {
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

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

}  // namespace cmaps::testing_server
