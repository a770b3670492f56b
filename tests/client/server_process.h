// A real cmaps-server for the CLI tests: the binary started as a child process on
// 127.0.0.1 port 0 (the port read from its "port N" line), with bounded waits, stopped
// by SIGTERM (SIGKILL after a grace period) when the object goes away.
#ifndef CMAPS_TESTS_CLIENT_SERVER_PROCESS_H_
#define CMAPS_TESTS_CLIENT_SERVER_PROCESS_H_

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cmaps::testing_client {

class ServerProcess {
 public:
  // Starts `binary --listen 127.0.0.1:0 --data-dir data_dir` plus `extra_args`, and
  // waits (at most `timeout_seconds`) for its port. ok() tells whether it came up.
  ServerProcess(const std::string& binary, const std::filesystem::path& data_dir,
                const std::vector<std::string>& extra_args = {},
                double timeout_seconds = 60);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool ok() const { return port_ > 0; }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  // What the server printed before its port (its error when it did not come up).
  const std::string& startup_output() const { return startup_output_; }

  // SIGTERM, then SIGKILL if it has not exited within `grace_seconds`; the exit status
  // (-1 when killed or not running).
  int Stop(double grace_seconds = 15);

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int port_ = 0;
  std::string startup_output_;
};

}  // namespace cmaps::testing_client

#endif  // CMAPS_TESTS_CLIENT_SERVER_PROCESS_H_
