// Checking a command's output files before it does any work, so that an hour of
// computation never ends in "cannot write", and no output ever replaces an input or
// another output (docs/INPUT.md, "Output files").
//
// Each output, once its symbolic links are followed as the atomic writer follows them
// (base/atomic_file.h), must be either absent or a regular file (not a folder, a
// device, a FIFO or a socket); its folder must exist and accept a new file (checked by
// creating and removing its temporary file); it must not be the same file as any
// input (same device and inode, so hard links and links count too) nor the same path
// or file as another output.
#ifndef CMAPS_BASE_OUTPUT_PATHS_H_
#define CMAPS_BASE_OUTPUT_PATHS_H_

#include <filesystem>
#include <span>
#include <string>

#include "absl/status/status.h"

namespace cmaps {

// A file as the user named it: `role` says where ("--out", "--shapes").
struct NamedPath {
  std::string role;
  std::filesystem::path path;
};

// OK, or the first broken rule: InvalidArgument (a folder, device, FIFO or socket; an
// input or another output), NotFound (a missing folder), PermissionDenied or
// Unavailable (a folder that refuses a new file, from base/file_error.h). The message
// starts with the role and the path. Inputs that do not exist are left to their
// readers.
absl::Status CheckOutputPaths(std::span<const NamedPath> outputs,
                              std::span<const NamedPath> inputs);

}  // namespace cmaps

#endif  // CMAPS_BASE_OUTPUT_PATHS_H_
