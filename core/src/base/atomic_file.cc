#include "cmaps/base/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "base/internal/temporary_files.h"
#include "cmaps/base/file_error.h"

namespace cmaps {
namespace {

// The kernel's limit on links followed in one path lookup (MAXSYMLINKS).
constexpr int kMaxLinks = 40;

absl::Status ErrnoError(const char* what, const std::filesystem::path& path) {
  return FileError(what, path.string(), errno);
}

// The rename must not replace a folder, device node, FIFO or socket (as root, rename
// onto /dev/full would replace the device node with a regular file).
absl::Status CheckReplaceable(const std::filesystem::path& target) {
  struct stat info = {};
  if (::lstat(target.c_str(), &info) != 0) {
    if (errno == ENOENT) return absl::OkStatus();
    return ErrnoError("inspect", target);
  }
  if (S_ISREG(info.st_mode)) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrCat(target.string(), ": exists and is not a regular file; not replaced"));
}

std::filesystem::path Folder(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

}  // namespace

absl::StatusOr<std::filesystem::path> ResolveOutputLinks(
    const std::filesystem::path& path) {
  std::filesystem::path current = path;
  for (int links = 0; links <= kMaxLinks; ++links) {
    struct stat info = {};
    if (::lstat(current.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return current;
    std::error_code error;
    const std::filesystem::path target = std::filesystem::read_symlink(current, error);
    if (error) return FileError("read the link", current.string(), error);
    current = target.is_absolute() ? target : Folder(current) / target;
  }
  return absl::InvalidArgumentError(absl::StrCat(path.string(), ": more than ", kMaxLinks,
                                                 " symbolic links to follow"));
}

std::filesystem::path TemporaryPathFor(const std::filesystem::path& path) {
  // An unresolvable chain of links: the commit fails with the reason.
  const std::filesystem::path target = ResolveOutputLinks(path).value_or(path);
  internal::RemoveStaleTemporaries(target);
  std::filesystem::path temporary =
      absl::StrCat(target.string(), ".tmp-", static_cast<int64_t>(::getpid()));
  internal::RegisterTemporary(temporary);
  return temporary;
}

void DiscardTemporaryFile(const std::filesystem::path& temporary) {
  ::unlink(temporary.c_str());
  internal::UnregisterTemporary(temporary);
}

absl::Status CommitTemporaryFile(const std::filesystem::path& temporary,
                                 const std::filesystem::path& path) {
  absl::StatusOr<std::filesystem::path> target = ResolveOutputLinks(path);
  absl::Status status = target.status();
  if (status.ok()) status = CheckReplaceable(*target);
  if (status.ok()) {
    const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) {
      status = ErrnoError("open", temporary);
    } else {
      if (::fsync(fd) != 0) status = ErrnoError("fsync", temporary);
      ::close(fd);
    }
  }
  if (status.ok() && ::rename(temporary.c_str(), target->c_str()) != 0) {
    status = ErrnoError("rename into", path);
  }
  if (!status.ok()) {
    DiscardTemporaryFile(temporary);
    return status;
  }
  internal::UnregisterTemporary(temporary);
  // Make the rename itself durable.
  const int dir_fd = ::open(Folder(*target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return absl::OkStatus();
}

absl::StatusOr<int> OpenTemporaryFile(const std::filesystem::path& temporary) {
  // O_NOFOLLOW: a link planted under the temporary's name is not followed.
  const int fd = ::open(temporary.c_str(),
                        O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) return ErrnoError("create", temporary);
  return fd;
}

absl::Status WriteFully(int fd, std::string_view bytes, const std::filesystem::path& path,
                        int64_t offset) {
  while (!bytes.empty()) {
    const ssize_t n = offset < 0 ? ::write(fd, bytes.data(), bytes.size())
                                 : ::pwrite(fd, bytes.data(), bytes.size(), offset);
    if (n < 0) {
      if (errno == EINTR) continue;
      return ErrnoError("write", path);
    }
    bytes.remove_prefix(static_cast<size_t>(n));
    if (offset >= 0) offset += n;
  }
  return absl::OkStatus();
}

absl::StatusOr<std::filesystem::path> StageFile(const std::filesystem::path& path,
                                                std::string_view bytes) {
  std::filesystem::path temporary = TemporaryPathFor(path);
  const absl::StatusOr<int> opened = OpenTemporaryFile(temporary);
  if (!opened.ok()) {
    internal::UnregisterTemporary(temporary);
    return opened.status();
  }
  const int fd = *opened;
  absl::Status status = WriteFully(fd, bytes, temporary);
  if (status.ok() && ::fsync(fd) != 0) status = ErrnoError("fsync", temporary);
  if (::close(fd) != 0 && status.ok()) status = ErrnoError("close", temporary);
  if (!status.ok()) {
    DiscardTemporaryFile(temporary);
    return status;
  }
  return temporary;
}

absl::Status WriteFileAtomically(const std::filesystem::path& path,
                                 std::string_view bytes) {
  absl::StatusOr<std::filesystem::path> temporary = StageFile(path, bytes);
  if (!temporary.ok()) return temporary.status();
  return CommitTemporaryFile(*temporary, path);
}

void RemoveTemporaryFilesOnSignal() { internal::InstallSignalCleanup(); }

}  // namespace cmaps
