#include "base/internal/temporary_files.h"

#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <string>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/string_view.h"

namespace cmaps::internal {
namespace {

// A slot is free, being filled, or holds a path the signal handler may remove. The
// handler reads only slots in state kReady, through lock-free atomics.
enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};

Slot g_slots[kMaxRegisteredTemporaries];

// Serialises Register and Unregister between threads: both read the paths of ready
// slots, which a thread claiming a freed slot overwrites (a data race ThreadSanitizer
// reported with threads writing files at once). The signal handler takes no lock.
std::mutex g_registry_mutex;

extern "C" void RemoveRegisteredAndReraise(int signal_number) {
  const int saved_errno = errno;
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) == kReady) ::unlink(slot.path);
  }
  errno = saved_errno;
  // SA_RESETHAND restored the default action: the signal ends the process as it would
  // have without this handler (once the handler returns and unblocks it).
  ::raise(signal_number);
}

bool IsRunning(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

void RegisterTemporary(const std::filesystem::path& temporary) {
  std::error_code error;
  const std::string path = std::filesystem::absolute(temporary, error).string();
  if (error || path.size() >= PATH_MAX) return;
  std::lock_guard lock(g_registry_mutex);
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) == kReady &&
        path == absl::string_view(slot.path)) {
      return;
    }
  }
  for (Slot& slot : g_slots) {
    int expected = kFree;
    if (slot.state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(slot.path, path.c_str(), path.size() + 1);
      slot.state.store(kReady, std::memory_order_release);
      return;
    }
  }
}

void UnregisterTemporary(const std::filesystem::path& temporary) {
  std::error_code error;
  const std::string path = std::filesystem::absolute(temporary, error).string();
  if (error) return;
  std::lock_guard lock(g_registry_mutex);
  for (Slot& slot : g_slots) {
    int expected = kReady;
    if (slot.state.load(std::memory_order_acquire) == kReady &&
        path == absl::string_view(slot.path)) {
      slot.state.compare_exchange_strong(expected, kFree);
    }
  }
}

void InstallSignalCleanup() {
  static std::atomic<bool> installed = false;
  if (installed.exchange(true)) return;
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old_action = {};
    if (::sigaction(signal_number, nullptr, &old_action) != 0) continue;
    // Keep what the caller set up (SIG_IGN under nohup, a handler of its own).
    if (old_action.sa_handler != SIG_DFL || (old_action.sa_flags & SA_SIGINFO) != 0) {
      continue;
    }
    struct sigaction action = {};
    action.sa_handler = RemoveRegisteredAndReraise;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    ::sigaction(signal_number, &action, nullptr);
  }
}

int RemoveStaleTemporaries(const std::filesystem::path& target) {
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const std::string prefix = target.filename().string() + ".tmp-";
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (!absl::StartsWith(name, prefix)) continue;
    const absl::string_view digits = absl::string_view(name).substr(prefix.size());
    int64_t pid = 0;
    if (digits.empty() || digits.size() > 10 ||
        !std::all_of(digits.begin(), digits.end(), absl::ascii_isdigit) ||
        !absl::SimpleAtoi(digits, &pid) || pid <= 0 || pid > INT_MAX) {
      continue;
    }
    if (pid == ::getpid() || IsRunning(static_cast<pid_t>(pid))) continue;
    struct stat info = {};
    if (::lstat(entry.path().c_str(), &info) != 0 || !S_ISREG(info.st_mode)) continue;
    if (::unlink(entry.path().c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace cmaps::internal
