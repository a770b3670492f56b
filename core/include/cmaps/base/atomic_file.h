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
absl::Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace cmaps

#endif  // CMAPS_BASE_ATOMIC_FILE_H_
