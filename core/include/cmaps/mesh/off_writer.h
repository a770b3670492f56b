// Writes a TriangleMesh as an ASCII OFF file (used by the default collection and tests).
#ifndef CMAPS_MESH_OFF_WRITER_H_
#define CMAPS_MESH_OFF_WRITER_H_

#include <filesystem>

#include "absl/status/status.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

// Full precision (%.17g); written atomically (base/atomic_file.h), so a reader never
// sees half a file.
absl::Status WriteOff(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace cmaps

#endif  // CMAPS_MESH_OFF_WRITER_H_
