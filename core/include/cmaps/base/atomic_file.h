// Writing a whole file so that readers (and a crash at any moment) see either the old
// file or the new one, never half of it. Every cmaps output file goes through this.
//
// Symbolic links are followed: when `path` is a link (or a chain of them), the file it
// finally points to is replaced, atomically, through a temporary file next to it; the
// link itself stays. A `path` that exists but is not a regular file (a folder, a
// device, a FIFO, a socket) is never replaced.
//
// Temporary files are named <target>.tmp-<pid>. They are removed when a write fails,
// on SIGINT / SIGTERM / SIGHUP once RemoveTemporaryFilesOnSignal() was called, and, for
// the temporaries a killed process left (SIGKILL, a crash), by the next write to the
// same path: a temporary whose <pid> is no running process is stale. (A process of
// another PID namespace writing into the same folder would look dead; cmaps assumes
// one namespace per folder.)
#ifndef CMAPS_BASE_ATOMIC_FILE_H_
#define CMAPS_BASE_ATOMIC_FILE_H_

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

// Writes `bytes` to `path` via its temporary file, fsync, rename and directory fsync.
// On failure the temporary file is removed and `path` is untouched.
absl::Status WriteFileAtomically(const std::filesystem::path& path,
                                 std::string_view bytes);

// The first half of WriteFileAtomically: `bytes` written and fsynced to the temporary
// file of `path`, whose name it returns. Finish with CommitTemporaryFile, or drop with
// DiscardTemporaryFile. For outputs that must appear together (a snapshot and its
// summary): stage each, then commit them one after the other.
absl::StatusOr<std::filesystem::path> StageFile(const std::filesystem::path& path,
                                                std::string_view bytes);

// For writers that stream output too large to hold in memory (CSV exports): write the
// whole file to TemporaryPathFor(path) with any stream, close it, then call
// CommitTemporaryFile, which makes it durable (fsync), renames it onto `path` (onto the
// file a link at `path` points to) and makes the rename durable (directory fsync). On
// failure the temporary file is removed and `path` is untouched; a writer that fails
// before committing calls DiscardTemporaryFile.
//
// TemporaryPathFor also starts the write: it removes stale temporaries of `path` and
// registers the new one for removal on a signal.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);
absl::Status CommitTemporaryFile(const std::filesystem::path& temporary,
                                 const std::filesystem::path& path);
void DiscardTemporaryFile(const std::filesystem::path& temporary);

// For such writers that write through a file descriptor (store/snapshot_writer.h):
// opens `temporary` (from TemporaryPathFor) for writing, created or truncated, never
// through a link planted under its name. The caller closes it.
absl::StatusOr<int> OpenTemporaryFile(const std::filesystem::path& temporary);
// Writes all of `bytes` to `fd`: at `offset` when it is >= 0, else at the file position;
// retries on EINTR. An error names `path`.
absl::Status WriteFully(int fd, std::string_view bytes, const std::filesystem::path& path,
                        int64_t offset = -1);

// The file a write to `path` replaces: `path` with every symbolic link followed (at
// most 40, as the kernel allows). `path` itself when it is no link or does not exist.
absl::StatusOr<std::filesystem::path> ResolveOutputLinks(
    const std::filesystem::path& path);

// Installs handlers for SIGINT, SIGTERM and SIGHUP (those whose disposition is still
// the default) that remove this process's registered temporary files, then let the
// signal end the process as it would have. For programs, once, at start (the CLI).
void RemoveTemporaryFilesOnSignal();

}  // namespace cmaps

#endif  // CMAPS_BASE_ATOMIC_FILE_H_
