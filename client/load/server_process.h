// `--spawn-server`: build/bin/cmaps-server as a child process on 127.0.0.1 (port 0,
// the kernel picks one) over a data folder of its own, optionally pinned to some CPUs.
// The child dies with this process (PR_SET_PDEATHSIG), so a crashed or killed load
// generator never leaves a server behind.
#ifndef CMAPS_CLIENT_LOAD_SERVER_PROCESS_H_
#define CMAPS_CLIENT_LOAD_SERVER_PROCESS_H_

#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps::load {

struct SpawnOptions {
  std::filesystem::path binary;    // cmaps-server
  std::filesystem::path data_dir;  // created if missing
  std::filesystem::path log_file;  // the server's stderr
  std::vector<int> cpus;           // sched_setaffinity of the child; empty: any
  std::vector<std::string> extra_flags;
};

class ServerProcess {
 public:
  // Starts the server and waits for its "port N" line (at most `timeout_seconds`).
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Spawn(
      const SpawnOptions& options, double timeout_seconds = 60);
  ~ServerProcess();  // Stop()

  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  // SIGTERM, then SIGKILL after `grace_seconds`; returns the exit code (-1: killed).
  int Stop(double grace_seconds = 5);

 private:
  ServerProcess(pid_t pid, FILE* out) : pid_(pid), out_(out) {}
  pid_t pid_;
  FILE* out_;  // the child's stdout, kept open so that its writes never fail
  int port_ = 0;
  int exit_code_ = 0;
};

// The folder of this executable (/proc/self/exe), where cmaps-server is built too.
std::filesystem::path ExecutableDir();

// "0,1" or "0-1" -> {0, 1}.
absl::StatusOr<std::vector<int>> ParseCpuList(const std::string& list);

// Pins the calling process (all its future threads) to `cpus`.
absl::Status PinToCpus(const std::vector<int>& cpus);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_SERVER_PROCESS_H_
