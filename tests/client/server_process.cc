#include "client/server_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace cmaps::testing_client {
namespace {

using Clock = std::chrono::steady_clock;

// The port of a "port N" line in `text`, 0 when there is none yet.
int PortIn(const std::string& text) {
  const size_t at = text.find("port ");
  if (at == std::string::npos || text.find('\n', at) == std::string::npos) return 0;
  return std::atoi(text.c_str() + at + 5);
}

}  // namespace

ServerProcess::ServerProcess(const std::string& binary,
                             const std::filesystem::path& data_dir,
                             const std::vector<std::string>& extra_args,
                             double timeout_seconds) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return;
  std::vector<std::string> args = {binary, "--listen", "127.0.0.1:0", "--data-dir",
                                   data_dir.string()};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  pid_ = fork();
  if (pid_ == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  stdout_fd_ = pipe_fds[0];
  if (pid_ < 0) return;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<int>(timeout_seconds * 1000));
  while (port_ == 0 && Clock::now() < deadline) {
    pollfd fd = {stdout_fd_, POLLIN, 0};
    const int left = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now())
            .count());
    if (poll(&fd, 1, std::max(left, 1)) <= 0) continue;
    char buffer[256];
    const ssize_t got = read(stdout_fd_, buffer, sizeof buffer);
    if (got <= 0) break;  // the server exited
    startup_output_.append(buffer, static_cast<size_t>(got));
    port_ = PortIn(startup_output_);
  }
}

int ServerProcess::Stop(double grace_seconds) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  int status = 0;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<int>(grace_seconds * 1000));
  pid_t done = 0;
  while ((done = waitpid(pid_, &status, WNOHANG)) == 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (done == 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    status = -1;
  }
  pid_ = -1;
  port_ = 0;
  if (stdout_fd_ >= 0) close(stdout_fd_);
  stdout_fd_ = -1;
  return status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

ServerProcess::~ServerProcess() { Stop(); }

}  // namespace cmaps::testing_client
