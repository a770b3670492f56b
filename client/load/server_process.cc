#include "server_process.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace cmaps::load {
namespace {

using Clock = std::chrono::steady_clock;

// In the child, after fork: never returns.
[[noreturn]] void ExecServer(const SpawnOptions& options, int out_fd, pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(126);
  dup2(out_fd, STDOUT_FILENO);
  const int log = open(options.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (log >= 0) dup2(log, STDERR_FILENO);
  if (!options.cpus.empty()) (void)PinToCpus(options.cpus);
  std::vector<std::string> args = {options.binary.string(), "--listen=127.0.0.1:0",
                                   "--data-dir=" + options.data_dir.string()};
  args.insert(args.end(), options.extra_flags.begin(), options.extra_flags.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  _exit(127);
}

// Reads one line from `out` within the deadline.
bool ReadLine(FILE* out, Clock::time_point deadline, std::string* line) {
  const int fd = fileno(out);
  while (Clock::now() < deadline) {
    pollfd ready{fd, POLLIN, 0};
    const int ms = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now())
            .count());
    if (poll(&ready, 1, std::max(ms, 1)) <= 0) continue;
    char c;
    const ssize_t n = read(fd, &c, 1);
    if (n <= 0) return false;
    if (c == '\n') return true;
    line->push_back(c);
  }
  return false;
}

}  // namespace

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Spawn(
    const SpawnOptions& options, double timeout_seconds) {
  if (access(options.binary.c_str(), X_OK) != 0) {
    return absl::NotFoundError(
        absl::StrCat(options.binary.string(), ": no server binary (--server-binary)"));
  }
  std::filesystem::create_directories(options.data_dir);
  int out[2];
  if (pipe(out) != 0) return absl::InternalError("pipe failed");
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return absl::InternalError("fork failed");
  if (pid == 0) {
    close(out[0]);
    ExecServer(options, out[1], parent);
  }
  close(out[1]);
  std::unique_ptr<ServerProcess> server(new ServerProcess(pid, fdopen(out[0], "r")));
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<int>(timeout_seconds * 1000));
  std::string line;
  if (!ReadLine(server->out_, deadline, &line) || line.rfind("port ", 0) != 0 ||
      !absl::SimpleAtoi(line.substr(5), &server->port_) || server->port_ <= 0) {
    return absl::UnavailableError(absl::StrCat("the server printed no port (got '", line,
                                               "'); see ", options.log_file.string()));
  }
  return server;
}

int ServerProcess::Stop(double grace_seconds) {
  if (pid_ <= 0) return exit_code_;
  kill(pid_, SIGTERM);
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<int>(grace_seconds * 1000));
  int status = 0;
  while (waitpid(pid_, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  pid_ = -1;
  if (out_ != nullptr) fclose(out_);
  out_ = nullptr;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return exit_code_;
}

ServerProcess::~ServerProcess() { Stop(); }

std::filesystem::path ExecutableDir() {
  std::error_code error;
  const std::filesystem::path self =
      std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::current_path() : self.parent_path();
}

absl::StatusOr<std::vector<int>> ParseCpuList(const std::string& list) {
  std::vector<int> cpus;
  for (const absl::string_view part : absl::StrSplit(list, ',', absl::SkipEmpty())) {
    const std::vector<absl::string_view> range = absl::StrSplit(part, '-');
    int low = 0, high = 0;
    if (range.size() > 2 || !absl::SimpleAtoi(range[0], &low) ||
        !absl::SimpleAtoi(range.back(), &high) || low < 0 || high < low ||
        high >= CPU_SETSIZE) {
      return absl::InvalidArgumentError(absl::StrCat("bad CPU list '", list, "'"));
    }
    for (int cpu = low; cpu <= high; ++cpu) cpus.push_back(cpu);
  }
  return cpus;
}

absl::Status PinToCpus(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) {
    return absl::InvalidArgumentError("sched_setaffinity failed (no such CPU?)");
  }
  return absl::OkStatus();
}

}  // namespace cmaps::load
