// Reads the OFF format into a MeshBuilder (see mesh_io.h for what is accepted).
#ifndef CMAPS_MESH_INTERNAL_OFF_READER_H_
#define CMAPS_MESH_INTERNAL_OFF_READER_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "mesh/internal/mesh_builder.h"

namespace cmaps::mesh_internal {

// `data` is the whole file. Errors carry the reason and, for text, the line number,
// but not the file name (the caller adds it). Sets the builder's format.
absl::Status ReadOff(absl::string_view data, MeshBuilder* builder);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_OFF_READER_H_
