#include "testing/fifo.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <future>
#include <thread>

#include "absl/strings/str_cat.h"

namespace cmaps::test {

absl::Status ReadFromFifo(
    const std::filesystem::path& path,
    const std::function<absl::Status(const std::filesystem::path&)>& read,
    std::chrono::milliseconds limit) {
  if (::mkfifo(path.c_str(), 0600) != 0) {
    return absl::InternalError(absl::StrCat("mkfifo ", path.string(), " failed"));
  }
  std::promise<absl::Status> promise;
  std::future<absl::Status> result = promise.get_future();
  std::thread reader([&] { promise.set_value(read(path)); });
  const bool prompt = result.wait_for(limit) == std::future_status::ready;
  // Unblock a reader stuck in open() or read(): a writer that comes and goes. Bounded:
  // a reader that still does not return fails the test when it finally does.
  for (int attempt = 0; !prompt && attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) ::close(fd);
    if (result.wait_for(std::chrono::milliseconds(100)) == std::future_status::ready) {
      break;
    }
  }
  reader.join();
  absl::Status status = result.get();
  if (!prompt) {
    return absl::DeadlineExceededError(
        absl::StrCat("blocked on the FIFO ", path.string(), " for over ", limit.count(),
                     " ms (then returned: ", status.ToString(), ")"));
  }
  return status;
}

}  // namespace cmaps::test
