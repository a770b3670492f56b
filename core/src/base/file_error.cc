#include "cmaps/base/file_error.h"

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace cmaps {
namespace {

absl::StatusCode CodeOf(int error_number) {
  switch (error_number) {
    case ENOENT:
    case ENOTDIR:
      return absl::StatusCode::kNotFound;
    case EACCES:
    case EPERM:
    case EROFS:
      return absl::StatusCode::kPermissionDenied;
    default:
      return absl::StatusCode::kUnavailable;
  }
}

}  // namespace

absl::Status FileError(absl::string_view what, absl::string_view name, int error_number) {
  return absl::Status(CodeOf(error_number), absl::StrCat(name, ": cannot ", what, ": ",
                                                         std::strerror(error_number)));
}

absl::Status FileError(absl::string_view what, absl::string_view name,
                       const std::error_code& error) {
  if (error.category() == std::generic_category() ||
      error.category() == std::system_category()) {
    return FileError(what, name, error.value());
  }
  return absl::UnavailableError(
      absl::StrCat(name, ": cannot ", what, ": ", error.message()));
}

absl::Status OpenError(const std::filesystem::path& path, absl::string_view name) {
  const int error_number = errno;
  if (error_number != 0) return FileError("open", name, error_number);
  std::error_code error;
  const bool exists = std::filesystem::exists(path, error);
  return FileError("open", name, exists || error ? EIO : ENOENT);
}

}  // namespace cmaps
