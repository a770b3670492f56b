// Loading a triangle mesh from OFF, OBJ, PLY or STL, refusing anything cmaps cannot
// trust, then validating and cleaning it (mesh_validation.h). docs/INPUT.md is the
// user-facing description of what is accepted.
//
// Formats (chosen by the extension, case-insensitive):
//   .off  ascii OFF, with the optional ST/C/N prefixes (extra values are ignored) and
//         '#' comments. Binary OFF, 4OFF and nOFF are refused.
//   .ply  ascii, binary_little_endian and binary_big_endian; any scalar type for x/y/z,
//         a list "vertex_indices" (or "vertex_index") of any integer type for faces;
//         other elements and properties are skipped.
//   .obj  "v" and "f" statements (indices "i", "i/t", "i//n", "i/t/n", negative ones
//         relative, lines continued by a trailing backslash); everything else ignored.
//         "mtllib" is never followed (no other file is ever opened).
//   .stl  binary (84 + 50 n bytes) or ascii ("solid" ... "endsolid", text only). STL
//         stores every triangle corner separately: exactly equal positions (with -0 ==
//         +0) are merged into one vertex, numbered in order of first appearance, so the
//         surface is connected. Ids are then cmaps' own, as STL has none.
// Faces with more than 3 vertices are fan-triangulated (v0 vi vi+1); faces with fewer
// than 3 are an error. Vertex ids are always the file's (0-based; OBJ's 1-based ids
// minus one); coordinates are kept as doubles, exactly as written.
//
// Every error names the file and the reason, e.g. "bad.off: header declares 2147483648
// vertices but the file can hold at most 12". Codes: NotFound (no such file),
// PermissionDenied / Unavailable (a file that cannot be opened, base/file_error.h),
// ResourceExhausted (beyond MeshLoadOptions limits), InvalidArgument (everything else:
// empty, garbage, truncated, non-finite coordinates, bad indices, unknown extension,
// not a regular file, and the fatal cases of mesh_validation.h).
//
// Why not OpenMesh's readers (the design card names OpenMesh): measured on the Debian
// OpenMesh 9.0, they cannot be made safe by checking the file first, short of parsing
// it completely: (1) a face's vertex count is read from the file and used to fill a
// vector before any importer call ("4000000000 0 1 2" in an OFF or an int-counted PLY
// list: 16 s, then std::bad_alloc); (2) after a parse failure the stream keeps failing
// and stale or uninitialized values become vertices and face sizes ("nan" in OFF gave
// vertices (0, 4.6e-41, -2.4e12); "inf" in PLY gave zeros, faces dropped, success); (3)
// the STL reader's corner map treats NaN as equal to any point, silently merging a NaN
// corner into a real vertex; (4) the OBJ reader drops a "v nan" vertex, shifting every
// later id, and silently drops faces with a repeated index; (5) coordinates go through
// float. OpenMesh stays the independent reference reader in tests/mesh.
#ifndef CMAPS_MESH_MESH_IO_H_
#define CMAPS_MESH_MESH_IO_H_

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/mesh/mesh_validation.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

// Size limits, checked before anything is allocated from a count the file declares
// (header counts are also checked against what the file's size can hold).
struct MeshLoadOptions {
  int64_t max_file_bytes = int64_t{1} << 30;  // 1 GiB; the file is read into memory
  int max_vertices = 20'000'000;              // #V after STL merging
  int max_faces = 40'000'000;                 // triangles, after fan triangulation

  // OK when every limit is positive and max_faces * 3 fits an int (face index arrays).
  absl::Status Validate() const;
};

// Reads, validates and cleans the mesh at `path`. The mesh name is the file stem;
// errors start with the file name (without directories). `report` (may be null)
// receives what was read and what cleaning did.
absl::StatusOr<TriangleMesh> LoadMesh(const std::filesystem::path& path,
                                      const MeshLoadOptions& options = {},
                                      MeshReport* report = nullptr);

// The same from the bytes of a file (an upload): `file_name` gives the format (its
// extension), the mesh name (its stem) and the error prefix. Nothing is read from disk.
absl::StatusOr<TriangleMesh> ParseMesh(std::string_view bytes, std::string_view file_name,
                                       const MeshLoadOptions& options = {},
                                       MeshReport* report = nullptr);

}  // namespace cmaps

#endif  // CMAPS_MESH_MESH_IO_H_
