#include "cmaps/base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"

namespace cmaps {
namespace {

absl::Status ErrnoError(const char* what, const std::filesystem::path& path) {
  return FileError(what, path.string(), errno);
}

absl::Status WriteAll(int fd, std::string_view bytes, const std::filesystem::path& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return ErrnoError("write", path);
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return absl::OkStatus();
}

}  // namespace

std::filesystem::path TemporaryPathFor(const std::filesystem::path& path) {
  return absl::StrCat(path.string(), ".tmp-", static_cast<int64_t>(::getpid()));
}

absl::Status CommitTemporaryFile(const std::filesystem::path& temporary,
                                 const std::filesystem::path& path) {
  absl::Status status;
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    status = ErrnoError("open", temporary);
  } else {
    if (::fsync(fd) != 0) status = ErrnoError("fsync", temporary);
    ::close(fd);
  }
  if (status.ok() && ::rename(temporary.c_str(), path.c_str()) != 0) {
    status = ErrnoError("rename into", path);
  }
  if (!status.ok()) {
    ::unlink(temporary.c_str());
    return status;
  }
  // Make the rename itself durable.
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return absl::OkStatus();
}

absl::Status WriteFileAtomically(const std::filesystem::path& path,
                                 std::string_view bytes) {
  const std::filesystem::path temp = TemporaryPathFor(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return ErrnoError("create", temp);
  absl::Status status = WriteAll(fd, bytes, temp);
  if (::close(fd) != 0 && status.ok()) status = ErrnoError("close", temp);
  if (!status.ok()) {
    ::unlink(temp.c_str());
    return status;
  }
  return CommitTemporaryFile(temp, path);
}

}  // namespace cmaps
