// Writing a whole file so that readers (and a crash at any moment) see either the old
// file or the new one, never half of it. Every cmaps output file goes through this.
#ifndef CMAPS_BASE_ATOMIC_FILE_H_
#define CMAPS_BASE_ATOMIC_FILE_H_

#include <filesystem>
#include <string_view>

#include "absl/status/status.h"

namespace cmaps {

// Writes `bytes` to `path` via `path`.tmp-<pid>, fsync, rename and directory fsync.
// On failure the temporary file is removed and `path` is untouched.
absl::Status WriteFileAtomically(const std::filesystem::path& path,
                                 std::string_view bytes);

// For writers that stream output too large to hold in memory (CSV exports): write the
// whole file to TemporaryPathFor(path) with any stream, close it, then call
// CommitTemporaryFile, which makes it durable (fsync), renames it onto `path` and makes
// the rename durable (directory fsync). On failure the temporary file is removed and
// `path` is untouched; a writer that fails before committing removes it itself.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);
absl::Status CommitTemporaryFile(const std::filesystem::path& temporary,
                                 const std::filesystem::path& path);

}  // namespace cmaps

#endif  // CMAPS_BASE_ATOMIC_FILE_H_
