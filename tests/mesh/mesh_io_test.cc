// LoadMesh / ParseMesh as a whole: options and limits, file-system errors, header
// counts no file can hold (fast, no big allocation: measured with a replaced global
// operator new), agreement with OpenMesh's readers on valid files, and the shared
// FAUST data (skipped when absent).
#include "cmaps/mesh/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "testing/fifo.h"
#include "testing/largest_allocation.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

absl::StatusOr<TriangleMesh> LoadBytes(const std::string& name, const std::string& bytes,
                                       const MeshLoadOptions& options = {},
                                       MeshReport* report = nullptr) {
  return LoadMesh(test::WriteFile(name, bytes), options, report);
}

void ExpectError(const absl::StatusOr<TriangleMesh>& result, absl::StatusCode code,
                 const std::string& message_start, const std::string& part = "") {
  ASSERT_FALSE(result.ok()) << "expected: " << message_start;
  EXPECT_EQ(result.status().code(), code) << result.status();
  EXPECT_THAT(std::string(result.status().message()), StartsWith(message_start));
  EXPECT_THAT(std::string(result.status().message()), HasSubstr(part));
}

TEST(MeshLoadOptionsTest, DefaultsValidateAndBadValuesDoNot) {
  EXPECT_TRUE(MeshLoadOptions().Validate().ok());
  MeshLoadOptions options;
  options.max_file_bytes = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.max_vertices = -1;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.max_faces = 0;
  EXPECT_FALSE(options.Validate().ok());
  options.max_faces = 800'000'000;  // 3 x that overflows an int
  EXPECT_FALSE(options.Validate().ok());
  ExpectError(LoadBytes("tet.off", test::ToOff(test::Tetrahedron()), options),
              absl::StatusCode::kInvalidArgument, "MeshLoadOptions: max_faces");
}

TEST(MeshIoTest, FileSystemErrorsNameTheFileOnly) {
  const auto dir = test::TestDir();
  ExpectError(LoadMesh(dir / "nope.off"), absl::StatusCode::kNotFound,
              "nope.off: no such file");
  std::filesystem::create_directories(dir / "folder.off");
  ExpectError(LoadMesh(dir / "folder.off"), absl::StatusCode::kInvalidArgument,
              "folder.off: not a regular file");
  ExpectError(
      LoadMesh(dir / "mesh.xyz"), absl::StatusCode::kInvalidArgument,
      "mesh.xyz: unknown mesh format (extension must be .off, .ply, .obj or .stl)");
  ExpectError(LoadBytes("noext", "OFF\n"), absl::StatusCode::kInvalidArgument,
              "noext: unknown mesh format");
  for (const char* name : {"e.off", "e.ply", "e.obj", "e.stl"}) {
    ExpectError(LoadBytes(name, ""), absl::StatusCode::kInvalidArgument,
                std::string(name) + ": the file is empty");
  }
}

TEST(MeshIoTest, ExtensionIsCaseInsensitiveAndNameIsTheStem) {
  const auto mesh = LoadBytes("My.Cube.OFF", test::ToOff(test::UnitCubeQuads()));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->name, "My.Cube");
  EXPECT_DOUBLE_EQ(SurfaceArea(*mesh), 6.0);
}

TEST(MeshIoTest, ParseMeshMatchesLoadMesh) {
  const std::string bytes =
      test::ToPly(test::UnitCubeQuads(), test::PlyEncoding::kBigEndian);
  MeshReport from_file, from_bytes;
  const auto a = LoadBytes("cube.ply", bytes, {}, &from_file);
  const auto b = ParseMesh(bytes, "uploads/user/cube.ply", {}, &from_bytes);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(b->name, "cube");
  EXPECT_EQ(a->vertices, b->vertices);
  EXPECT_EQ(a->faces, b->faces);
  EXPECT_EQ(from_file.FullReport(), from_bytes.FullReport());
  ExpectError(ParseMesh("ply\n", "uploads/user/bad.ply"),
              absl::StatusCode::kInvalidArgument, "bad.ply: ");
}

TEST(MeshIoTest, LimitsAreResourceExhausted) {
  MeshLoadOptions small;
  small.max_file_bytes = 100;
  const std::string cube = test::ToOff(test::UnitCubeQuads());
  ExpectError(LoadBytes("big.off", cube, small), absl::StatusCode::kResourceExhausted,
              "big.off: " + std::to_string(cube.size()) +
                  " bytes, more than max_file_bytes = 100");
  ExpectError(ParseMesh(cube, "big.off", small), absl::StatusCode::kResourceExhausted,
              "big.off: ");

  MeshLoadOptions few;
  few.max_vertices = 7;
  few.max_faces = 11;
  ExpectError(LoadBytes("v.off", cube, few), absl::StatusCode::kResourceExhausted,
              "v.off: header declares 8 vertices, more than max_vertices = 7");
  ExpectError(LoadBytes("v.obj", test::ToObj(test::UnitCubeQuads()), few),
              absl::StatusCode::kResourceExhausted,
              "v.obj: line 9: more than max_vertices = 7");
  few.max_vertices = 8;
  // 6 quads pass the header check and become 12 triangles.
  ExpectError(LoadBytes("f.off", cube, few), absl::StatusCode::kResourceExhausted,
              "f.off: line 16: more than max_faces = 11 triangles");
  ExpectError(LoadBytes("f.stl", test::ToStlBinary(test::UnitCubeTriangles()), few),
              absl::StatusCode::kResourceExhausted,
              "f.stl: header declares 12 faces, more than max_faces = 11");
  ExpectError(
      LoadBytes("f.ply",
                test::ToPly(test::UnitCubeTriangles(), test::PlyEncoding::kAscii), few),
      absl::StatusCode::kResourceExhausted, "f.ply: header declares 12 faces");
}

// Runs `load`; returns its largest allocation, and its time in *seconds.
template <typename Load>
size_t LargestAllocation(Load load, double* seconds) {
  const auto start = std::chrono::steady_clock::now();
  const size_t largest = test::LargestAllocationDuring(load);
  *seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return largest;
}

TEST(MeshIoTest, HugeDeclaredCountsFailFastWithoutBigAllocations) {
  auto le = [](auto value) { return test::LittleEndianBytes(&value, sizeof(value)); };
  std::string stl = test::ToStlBinary(test::UnitCubeTriangles());
  stl.replace(80, 4, le(uint32_t{2147483648u}));
  const std::string ply_tail =
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  const struct {
    std::string name, bytes, message;
  } cases[] = {
      {"huge.off", "OFF\n2147483648 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "huge.off: header declares 2147483648 vertices but the file can hold at most 3"},
      {"hugef.off", "OFF\n3 4294967295 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "hugef.off: header declares 4294967295 faces but the file can hold at most 1"},
      {"valence.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4294967295 0 1 2\n",
       "valence.off: line 6: face 0 declares 4294967295 vertices but its line holds 3"},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\n" + ply_tail +
           std::string(36, '\0') + le(uint32_t{3}) + std::string(12, '\0'),
       "huge.ply: header declares 2147483648 vertices but the file can hold at most 4"},
      {"hugea.ply",
       "ply\nformat ascii 1.0\nelement vertex 9223372036854775807\n" + ply_tail +
           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "hugea.ply: header declares 9223372036854775807 vertices but the file can hold at "
       "most"},
      {"list.ply",
       "ply\nformat binary_big_endian 1.0\nelement vertex 3\n" + ply_tail +
           std::string(36, '\0') + test::BigEndianBytes("\xff\xff\xff\xff", 4) +
           std::string(12, '\0'),
       "list.ply: truncated: face 0 of 1 declares a list of 4294967295 items"},
      {"huge.stl", stl, "huge.stl: binary STL header declares 2147483648 triangles"},
  };
  for (const auto& c : cases) {
    const auto path = test::WriteFile(c.name, c.bytes);
    absl::StatusOr<TriangleMesh> result = absl::InternalError("unset");
    double seconds = 0;
    const size_t largest = LargestAllocation([&] { result = LoadMesh(path); }, &seconds);
    ExpectError(result, absl::StatusCode::kInvalidArgument, c.message);
    EXPECT_LT(largest, size_t{1} << 20) << c.name;  // never sized from the header
    EXPECT_LT(seconds, 0.5) << c.name;
  }
}

// Random corruption of valid files (flipped, overwritten, inserted bytes; cuts): every
// result is either a valid mesh or an error naming the file, fast, without a large
// allocation. Run under CMAPS_SANITIZE this also checks every read stays in bounds.
TEST(MeshIoTest, CorruptedFilesNeverCrash) {
  const test::Soup cube = test::UnitCubeQuads();
  const test::Soup triangles = test::UnitCubeTriangles();
  const struct {
    std::string name, bytes;
  } files[] = {
      {"c.off", test::ToOff(cube)},
      {"c.obj", test::ToObj(cube)},
      {"a.ply", test::ToPly(cube, test::PlyEncoding::kAscii)},
      {"l.ply",
       test::ToPly(cube, test::PlyEncoding::kLittleEndian, {"double", "int", "uint"})},
      {"b.ply", test::ToPly(cube, test::PlyEncoding::kBigEndian)},
      {"a.stl", test::ToStlAscii(triangles)},
      {"b.stl", test::ToStlBinary(triangles)},
  };
  std::mt19937 random(31);
  int accepted = 0, refused = 0;
  for (const auto& file : files) {
    for (int trial = 0; trial < 400; ++trial) {
      std::string bytes = file.bytes;
      std::uniform_int_distribution<size_t> position(0, bytes.size() - 1);
      std::uniform_int_distribution<int> byte(0, 255);
      const int edits = 1 + trial % 4;
      for (int e = 0; e < edits; ++e) {
        switch ((trial + e) % 5) {
          case 0:
            bytes[position(random)] ^= static_cast<char>(1 << (trial % 8));
            break;
          case 1:
            bytes[position(random)] = static_cast<char>(byte(random));
            break;
          case 2:
            bytes.insert(position(random), 1, "0123456789 -.e\n\xff"[trial % 17]);
            break;
          case 3:
            bytes.resize(position(random));
            break;
          default:
            bytes[position(random)] = "9\n -"[trial % 4];
        }
        if (bytes.empty()) bytes.push_back('x');  // not = "x": GCC 12's -Wrestrict
      }
      absl::StatusOr<TriangleMesh> result = absl::InternalError("unset");
      double seconds = 0;
      const size_t largest =
          LargestAllocation([&] { result = ParseMesh(bytes, file.name); }, &seconds);
      EXPECT_LT(largest, size_t{1} << 20) << file.name << " trial " << trial;
      EXPECT_LT(seconds, 0.5) << file.name << " trial " << trial;
      if (result.ok()) {
        ++accepted;
        ASSERT_GT(result->num_faces(), 0);
        ASSERT_GE(result->faces.minCoeff(), 0);
        ASSERT_LT(result->faces.maxCoeff(), result->num_vertices());
        ASSERT_TRUE(result->vertices.allFinite());
      } else {
        ++refused;
        EXPECT_THAT(std::string(result.status().message()), StartsWith(file.name + ": "));
      }
    }
  }
  // Both outcomes occur: corruption of a coordinate digit is still a valid mesh.
  EXPECT_GT(accepted, 50);
  EXPECT_GT(refused, 500);
}

// ---- Agreement with OpenMesh's readers on valid files ------------------------------

using OpenMeshTriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// The triangle with its smallest id first, orientation kept.
std::array<int, 3> Canonical(std::array<int, 3> t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

// EXPECTs that OpenMesh reads `path` as the same vertices (to float precision: it reads
// floats) and the same triangles, in order, up to rotation.
void ExpectSameAsOpenMesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
  OpenMeshTriMesh reference;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(reference, path.string())) << path;
  ASSERT_EQ(static_cast<int>(reference.n_vertices()), mesh.num_vertices());
  ASSERT_EQ(static_cast<int>(reference.n_faces()), mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const auto p = reference.point(OpenMeshTriMesh::VertexHandle(v));
    for (int c = 0; c < 3; ++c) {
      const double ours = mesh.vertices(v, c);
      ASSERT_NEAR(p[c], ours, 2e-7 * std::max(1.0, std::abs(ours))) << "vertex " << v;
    }
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::array<int, 3> theirs;
    int k = 0;
    for (auto vh : reference.fv_range(OpenMeshTriMesh::FaceHandle(f)))
      theirs[k++] = vh.idx();
    const std::array<int, 3> ours = {mesh.faces(f, 0), mesh.faces(f, 1),
                                     mesh.faces(f, 2)};
    ASSERT_EQ(Canonical(theirs), Canonical(ours)) << "face " << f;
  }
}

TEST(MeshIoTest, AgreesWithOpenMeshOnValidFiles) {
  const test::Soup cube = test::UnitCubeQuads();
  const test::Soup tet = test::Tetrahedron();
  const struct {
    std::string name, bytes;
  } files[] = {
      {"cube.off", test::ToOff(cube)},
      {"cube.obj", test::ToObj(cube)},
      {"cube_a.ply", test::ToPly(cube, test::PlyEncoding::kAscii)},
      {"cube_l.ply", test::ToPly(cube, test::PlyEncoding::kLittleEndian)},
      {"tet.off", test::ToOff(tet)},
      {"tet_a.stl", test::ToStlAscii(tet)},
      {"tet_b.stl", test::ToStlBinary(tet)},
  };
  for (const auto& file : files) {
    SCOPED_TRACE(file.name);
    const auto path = test::WriteFile(file.name, file.bytes);
    const auto mesh = LoadMesh(path);
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    ExpectSameAsOpenMesh(*mesh, path);
  }
}

// ---- The shared benchmark data -------------------------------------------------------

std::filesystem::path SharedData(const std::string& relative) {
  return std::filesystem::path(CMAPS_SHARED_DATA_DIR) / relative;
}

void CheckSharedMesh(const std::string& relative, int vertices, int faces,
                     const std::string& format) {
  const auto path = SharedData(relative);
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  MeshReport report;
  const auto start = std::chrono::steady_clock::now();
  const auto mesh = LoadMesh(path, {}, &report);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
          .count();
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  std::cout << report.BriefReport() << " [" << report.format << ", " << ms << " ms]\n";
  EXPECT_EQ(mesh->name, "tr_reg_000");
  EXPECT_EQ(report.format, format);
  EXPECT_EQ(mesh->num_vertices(), vertices);
  EXPECT_EQ(mesh->num_faces(), faces);
  EXPECT_EQ(report.degenerate_faces_removed + report.duplicate_faces_removed, 0);
  EXPECT_TRUE(report.is_manifold());
  EXPECT_EQ(report.num_components, 1);
  ExpectSameAsOpenMesh(*mesh, path);
}

TEST(MeshIoTest, LoadsFaust5kOff) {
  CheckSharedMesh("faust5k/tr_reg_000.off", 4999, 9994, "off ascii");
}

TEST(MeshIoTest, LoadsFaust10BinaryPly) {
  CheckSharedMesh("faust10/tr_reg_000.ply", 6890, 13776, "ply binary_little_endian");
}

TEST(MeshIoTest, AFifoIsRefusedWithoutBlocking) {
  const absl::Status status =
      test::ReadFromFifo(test::TestDir() / "fifo.off",
                         [](const auto& path) { return LoadMesh(path).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps
