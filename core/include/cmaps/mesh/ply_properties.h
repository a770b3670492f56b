// The per-vertex properties of a PLY file (colours, normals, scalars, ...) as doubles,
// for attributes that ride on a mesh's vertices. The same parser as LoadMesh's PLY
// reader (ascii, binary_little_endian, binary_big_endian; the header and body rules of
// mesh_io.h and docs/INPUT.md), so a file either reader accepts is read the same way,
// and the whole body is checked, not only the vertex element.
//
// Errors are InvalidArgument and start with the file name, as LoadMesh's do, e.g.
// "c.ply: truncated: the file ends in vertex 1 of 2" or "c.ply: header declares
// 2147483648 vertices but the file can hold at most 4"; ResourceExhausted beyond
// MeshLoadOptions' max_file_bytes or max_vertices (checked before anything is
// allocated from a count the file declares).
#ifndef CMAPS_MESH_PLY_PROPERTIES_H_
#define CMAPS_MESH_PLY_PROPERTIES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "cmaps/mesh/mesh_io.h"

namespace cmaps {

// The scalar types of PLY ("char"/"int8", "uchar"/"uint8", ..., "double"/"float64").
enum class PlyScalarType {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

// One property of the "vertex" element, as the header declares it.
struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyScalarType type = PlyScalarType::kFloat32;  // of the value, or of a list's items
};

// The properties of the file's "vertex" element, in header order (the body is not
// read). InvalidArgument on a malformed header, no vertex element or two of them.
absl::StatusOr<std::vector<PlyProperty>> ListPlyVertexProperties(
    std::string_view bytes, std::string_view file_name);

struct PlyVertexValues {
  int64_t num_vertices = 0;
  std::vector<PlyScalarType> types;  // of each requested property, in request order
  // num_vertices rows of one value per requested property: exactly the file's value
  // (integers exact, floats widened; NaN and infinities are returned as read).
  std::vector<double> values;
};

// The scalar vertex properties `names` (distinct; each must be declared and not be a
// list) of every vertex, in file order. `options`: max_file_bytes and max_vertices
// apply (max_faces does not: faces are only checked, never kept).
absl::StatusOr<PlyVertexValues> ReadPlyVertexProperties(
    std::string_view bytes, std::string_view file_name,
    absl::Span<const std::string> names, const MeshLoadOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_MESH_PLY_PROPERTIES_H_
