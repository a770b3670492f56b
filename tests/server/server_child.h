// cmaps-server as a child process for the tests that signal it (process_test.cc, and
// the crash test's kills of a server during builds, tests/crash): started on
// 127.0.0.1 with the kernel's choice of port, killed (SIGKILL) and reaped when the
// object goes away. Plus the waits and listings those tests share.
#ifndef CMAPS_TESTS_SERVER_SERVER_CHILD_H_
#define CMAPS_TESTS_SERVER_SERVER_CHILD_H_

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "server_fixture.h"

namespace cmaps::testing_server {

class ServerProcess {
 public:
  // Starts `binary --listen=127.0.0.1:0 --data-dir=DATA --grace-seconds=G` and reads
  // the port from its first line ("port N"); port() is 0 when it printed none.
  ServerProcess(const std::string& binary, const std::filesystem::path& data_dir,
                double grace_seconds);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  void Signal(int number) const;
  // Reaps the process: its exit status, -1 when a signal ended it.
  int Wait();

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

// Health checks until SERVING (at most 200, 50 ms apart).
bool WaitServing(Stubs& stubs);

// The names of the regular files under `dir` (recursively), sorted.
std::vector<std::string> FilesUnder(const std::filesystem::path& dir);

}  // namespace cmaps::testing_server

#endif  // CMAPS_TESTS_SERVER_SERVER_CHILD_H_
