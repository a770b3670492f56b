// The status of a file that cannot be opened, read or written, with the same code
// wherever it happens (mesh, CSV, ground truth and snapshot readers, atomic writes):
//
//   NotFound          the file or a folder on its path does not exist (ENOENT, ENOTDIR)
//   PermissionDenied  access is refused (EACCES, EPERM, EROFS)
//   Unavailable       any other failure of the system (EIO, EMFILE, ENOSPC, ...), which
//                     retrying may cure
//
// The message is "<name>: cannot <what>: <reason>", so that it starts with the file's
// name like every other input error (docs/INPUT.md).
#ifndef CMAPS_BASE_FILE_ERROR_H_
#define CMAPS_BASE_FILE_ERROR_H_

#include <filesystem>
#include <system_error>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace cmaps {

// `error_number` is an errno value; `name` is how the file is named to the user.
absl::Status FileError(absl::string_view what, absl::string_view name, int error_number);
absl::Status FileError(absl::string_view what, absl::string_view name,
                       const std::error_code& error);

// After an open of `path` failed (std::ifstream, std::fopen, ::open): FileError("open")
// from errno, or, when errno says nothing, from whether `path` exists.
absl::Status OpenError(const std::filesystem::path& path, absl::string_view name);
inline absl::Status OpenError(const std::filesystem::path& path) {
  return OpenError(path, path.string());
}

}  // namespace cmaps

#endif  // CMAPS_BASE_FILE_ERROR_H_
