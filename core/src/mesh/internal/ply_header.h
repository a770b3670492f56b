// The header of a PLY file: its encoding, then its elements and their properties in
// the order the body holds them. Shared by the mesh reader (ply_reader.h) and the
// vertex property reader (cmaps/mesh/ply_properties.h), so that both accept exactly
// the same headers.
#ifndef CMAPS_MESH_INTERNAL_PLY_HEADER_H_
#define CMAPS_MESH_INTERNAL_PLY_HEADER_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "cmaps/mesh/ply_properties.h"

namespace cmaps::mesh_internal {

using PlyType = PlyScalarType;

// Inline: the binary body reader asks once per value.
inline int SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 8;
}

inline bool IsInteger(PlyType type) {
  return type != PlyType::kFloat32 && type != PlyType::kFloat64;
}

struct PlyHeaderProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only, always an integer type
  PlyType type = PlyType::kFloat32;      // the scalar, or the list items
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyHeaderProperty> properties;
};

enum class PlyEncoding { kAscii, kLittleEndian, kBigEndian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after the end_header line
  int body_line = 0;       // line number of that byte
};

// Parses the header at the start of `data` (the whole file). Errors carry the reason
// and the header line, not the file name (the caller adds it).
absl::Status ParsePlyHeader(absl::string_view data, PlyHeader* header);

// "ply ascii", "ply binary_little_endian" or "ply binary_big_endian".
const char* PlyFormatName(PlyEncoding encoding);

// The index of the element called `name`, -1 if there is none; InvalidArgument if
// there are two (which one would a reader mean?).
absl::Status FindPlyElement(const PlyHeader& header, absl::string_view name, int* index);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_PLY_HEADER_H_
