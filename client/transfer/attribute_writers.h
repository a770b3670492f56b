// Writing a transferred attribute: a CSV that ReadValuesCsv reads back, or the target
// mesh carrying it (PLY: x y z, the display colour as red/green/blue and the values as
// properties of their own; OBJ: the UVs as one "vt" per vertex). Real values are
// printed with 17 significant digits, so they read back exactly.
#ifndef CMAPS_CLIENT_TRANSFER_ATTRIBUTE_WRITERS_H_
#define CMAPS_CLIENT_TRANSFER_ATTRIBUTE_WRITERS_H_

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "cmaps/transfer/attributes.h"
#include "transfer/attribute_colors.h"

namespace cmaps::cli {

// "vertex,<columns>" then one row per vertex. Columns: red,green,blue (colour), u,v
// (UV), label (label), the channel's name (scalar), <name>_0.. (vector).
std::string AttributeCsv(const AttributeChannel& channel);

// ascii PLY of `mesh` with the channel; `colors` (one per vertex) become its vertex
// colours, so any viewer shows the attribute.
std::string PlyWithAttribute(const TriangleMesh& mesh, const AttributeChannel& channel,
                             const std::vector<Rgb>& colors);

// OBJ of `mesh` with "vt" k for vertex k; InvalidArgument unless the channel is a UV.
absl::StatusOr<std::string> ObjWithUvs(const TriangleMesh& mesh,
                                       const AttributeChannel& channel);

// By the extension of `path` (.csv, .ply or .obj), atomically. `mesh` may be null for
// .csv only (else FailedPrecondition).
absl::Status WriteTransferredAttribute(const std::filesystem::path& path,
                                       const TriangleMesh* mesh,
                                       const AttributeChannel& channel,
                                       const std::vector<Rgb>& colors);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_ATTRIBUTE_WRITERS_H_
