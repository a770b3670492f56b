// Test helpers for the mesh readers and writers: small polygon soups built in code,
// serialised to every format LoadMesh reads by writers written independently of the
// readers, written to files in a per-test temporary directory.
#ifndef CMAPS_TESTS_TESTING_MESH_FILES_H_
#define CMAPS_TESTS_TESTING_MESH_FILES_H_

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps::test {

// Vertices and polygons (0-based ids), exactly what a file should contain.
struct Soup {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::vector<int>> faces;
};

Soup Tetrahedron();        // 4 vertices, 4 outward triangles, area 3/2 + sqrt(3)/2
Soup UnitCubeQuads();      // 8 vertices, 6 outward quads
Soup UnitCubeTriangles();  // the same cube, 12 triangles (each quad split 0-1-2, 0-2-3)
TriangleMesh ToMesh(const Soup& soup,
                    const std::string& name = "mesh");  // triangles only

std::string ToOff(const Soup& soup);
std::string ToObj(const Soup& soup);
enum class PlyEncoding { kAscii, kLittleEndian, kBigEndian };
struct PlyTypes {
  std::string coordinate = "float";  // PLY type of x, y, z
  std::string count = "uchar";       // list count type
  std::string index = "int";         // list item type
};
std::string ToPly(const Soup& soup, PlyEncoding encoding, const PlyTypes& types = {});
// STL needs triangles: every face must have 3 vertices.
std::string ToStlAscii(const Soup& soup);
std::string ToStlBinary(const Soup& soup, const std::string& header = "cmaps test");

// EXPECTs that `mesh` holds exactly the vertices (bit for bit) and triangles of `soup`
// (every face of `soup` a triangle), in order.
void ExpectMeshIs(const TriangleMesh& mesh, const Soup& soup);

// Bytes of `value` in the given byte order (for hand-made binary files).
std::string LittleEndianBytes(const void* value, int size);
std::string BigEndianBytes(const void* value, int size);

// A fresh empty directory for the current test.
std::filesystem::path TestDir();
// Writes `bytes` to TestDir() / name and returns the path.
std::filesystem::path WriteFile(const std::string& name, const std::string& bytes);

// The reader tests' preamble: `bytes` written to TestDir() / name, then LoadMesh with
// the default options.
absl::StatusOr<TriangleMesh> LoadBytes(const std::string& name, const std::string& bytes,
                                       MeshReport* report = nullptr);
// EXPECTs an InvalidArgument whose message starts with "<file>: " and holds `part`.
void ExpectRefused(const absl::StatusOr<TriangleMesh>& result, const std::string& file,
                   const std::string& part);

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_MESH_FILES_H_
