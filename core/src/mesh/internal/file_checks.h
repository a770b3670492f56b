// What every parser of the mesh area checks before it reads a file's bytes, and the
// file-name prefix of its errors, so that LoadMesh, ParseMesh and
// ReadPlyVertexProperties refuse and word the same cases alike.
#ifndef CMAPS_MESH_INTERNAL_FILE_CHECKS_H_
#define CMAPS_MESH_INTERNAL_FILE_CHECKS_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "cmaps/mesh/mesh_io.h"

namespace cmaps::mesh_internal {

// InvalidArgument "MeshLoadOptions: ..." unless options.Validate() passes.
absl::Status CheckOptions(const MeshLoadOptions& options);

// InvalidArgument for an empty file, ResourceExhausted beyond max_file_bytes.
absl::Status CheckSize(const std::string& file, uint64_t bytes,
                       const MeshLoadOptions& options);

// `status` with "<file>: " before its message, its code kept.
absl::Status InFile(const std::string& file, const absl::Status& status);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_FILE_CHECKS_H_
