// Reading the per-vertex attribute of a source shape for `cmaps transfer`: vertex
// colours from a PLY file, texture coordinates from an OBJ file, or a CSV of values.
// Vertex ids are the file's (0-based), as everywhere in cmaps, and every reader checks
// that the file describes exactly `vertices` vertices, the source shape's count.
#ifndef CMAPS_CLIENT_TRANSFER_ATTRIBUTE_READERS_H_
#define CMAPS_CLIENT_TRANSFER_ATTRIBUTE_READERS_H_

#include <cstdint>
#include <filesystem>
#include <optional>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "cmaps/transfer/attributes.h"

namespace cmaps::cli {

// PLY vertex colours (properties red/green/blue, r/g/b or diffuse_red/..., one of each;
// read by core's PLY parser, cmaps/mesh/ply_properties.h, with its limits and errors):
// a kColor channel "color" in [0, 1] (8-bit values / 255, 16-bit / 65535, others
// clamped; NaN gives 0).
absl::StatusOr<AttributeChannel> ReadPlyColors(const std::filesystem::path& path,
                                               absl::string_view bytes);

// OBJ texture coordinates: a kUv channel "uv". A vertex takes the "vt" its face
// corners name; a vertex whose corners name different coordinates sits on a texture
// seam and has no single UV: refused, naming the vertex (give a CSV instead). Without
// any face naming a "vt", the file must list one "vt" per "v" (vertex k takes vt k).
// Vertices in no face take (0, 0).
absl::StatusOr<AttributeChannel> ReadObjUvs(const std::filesystem::path& path,
                                            absl::string_view bytes);

// A CSV of "vertex,value[,value...]" rows (an optional header line naming the
// columns), every vertex 0..vertices-1 exactly once, in any order. `kind`: nullopt
// takes it from the header (red,green,blue: colour; u,v: UV; label: label) or else from
// the column count (one: scalar, more: vector).
absl::StatusOr<AttributeChannel> ReadValuesCsv(const std::filesystem::path& path,
                                               absl::string_view bytes, int64_t vertices,
                                               std::optional<AttributeKind> kind);

// The attribute of `path` by its extension (.ply, .obj or .csv), checked against
// `vertices`; `csv_kind` applies to CSV files only. `mesh` (may be null) receives the
// file's mesh when it is a mesh file (loaded as cmaps loads meshes), else nullopt.
absl::StatusOr<AttributeChannel> ReadSourceAttribute(
    const std::filesystem::path& path, int64_t vertices,
    std::optional<AttributeKind> csv_kind, std::optional<TriangleMesh>* mesh);

// "scalar", "vector", "color", "uv" or "label" (the --kind flag).
absl::StatusOr<AttributeKind> ParseAttributeKind(absl::string_view name);
absl::string_view AttributeKindName(AttributeKind kind);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_ATTRIBUTE_READERS_H_
