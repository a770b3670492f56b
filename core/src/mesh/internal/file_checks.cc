#include "mesh/internal/file_checks.h"

#include "absl/strings/str_cat.h"

namespace cmaps::mesh_internal {

absl::Status CheckOptions(const MeshLoadOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("MeshLoadOptions: ", s.message()));
  }
  return absl::OkStatus();
}

absl::Status CheckSize(const std::string& file, uint64_t bytes,
                       const MeshLoadOptions& options) {
  if (bytes == 0)
    return absl::InvalidArgumentError(absl::StrCat(file, ": the file is empty"));
  if (bytes > static_cast<uint64_t>(options.max_file_bytes)) {
    return absl::ResourceExhaustedError(
        absl::StrCat(file, ": ", bytes,
                     " bytes, more than max_file_bytes = ", options.max_file_bytes));
  }
  return absl::OkStatus();
}

absl::Status InFile(const std::string& file, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(file, ": ", status.message()));
}

}  // namespace cmaps::mesh_internal
