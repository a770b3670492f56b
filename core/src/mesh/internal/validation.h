// The body of ValidateAndClean without the mesh-name prefix on errors, so that
// LoadMesh can prefix the file name instead.
#ifndef CMAPS_MESH_INTERNAL_VALIDATION_H_
#define CMAPS_MESH_INTERNAL_VALIDATION_H_

#include "absl/status/status.h"
#include "cmaps/mesh/mesh_validation.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps::mesh_internal {

// Cleans `*mesh` in place and fills the validation fields of `*report` (the loader's
// fields are left alone). Both non-null.
absl::Status ValidateAndCleanInPlace(TriangleMesh* mesh, MeshReport* report);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_VALIDATION_H_
