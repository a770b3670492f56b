// The temporary files of atomic writes (base/atomic_file.h): those this process has
// open, so that a signal can remove them, and the stale ones killed processes left.
#ifndef CMAPS_BASE_INTERNAL_TEMPORARY_FILES_H_
#define CMAPS_BASE_INTERNAL_TEMPORARY_FILES_H_

#include <filesystem>

namespace cmaps::internal {

// At most kMaxRegisteredTemporaries at once (more are written but not removed on a
// signal); the handler can only use memory reserved in advance.
inline constexpr int kMaxRegisteredTemporaries = 16;

void RegisterTemporary(const std::filesystem::path& temporary);
void UnregisterTemporary(const std::filesystem::path& temporary);

// See RemoveTemporaryFilesOnSignal in atomic_file.h.
void InstallSignalCleanup();

// Removes the regular files <target>.tmp-<pid> next to `target` whose <pid> is not
// this process and names no running process. Returns how many it removed.
int RemoveStaleTemporaries(const std::filesystem::path& target);

}  // namespace cmaps::internal

#endif  // CMAPS_BASE_INTERNAL_TEMPORARY_FILES_H_
