#include "testing/mesh_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "absl/strings/str_cat.h"

namespace cmaps::test {
namespace {

// %.17g: every double written exactly (shortest round trip not needed).
std::string Number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// Writes `value` as PLY type `type` in the given order.
std::string PlyBinary(const std::string& type, double value, bool big) {
  auto bytes = [&](auto typed) {
    return big ? BigEndianBytes(&typed, sizeof(typed))
               : LittleEndianBytes(&typed, sizeof(typed));
  };
  if (type == "char" || type == "int8") return bytes(static_cast<int8_t>(value));
  if (type == "uchar" || type == "uint8") return bytes(static_cast<uint8_t>(value));
  if (type == "short" || type == "int16") return bytes(static_cast<int16_t>(value));
  if (type == "ushort" || type == "uint16") return bytes(static_cast<uint16_t>(value));
  if (type == "int" || type == "int32") return bytes(static_cast<int32_t>(value));
  if (type == "uint" || type == "uint32") return bytes(static_cast<uint32_t>(value));
  if (type == "float" || type == "float32") return bytes(static_cast<float>(value));
  if (type == "double" || type == "float64") return bytes(value);
  throw std::invalid_argument("unknown PLY type " + type);
}

std::array<float, 3> Normal(const Soup& soup, const std::vector<int>& f) {
  const auto& a = soup.vertices[f[0]];
  const auto& b = soup.vertices[f[1]];
  const auto& c = soup.vertices[f[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {static_cast<float>(u[1] * v[2] - u[2] * v[1]),
          static_cast<float>(u[2] * v[0] - u[0] * v[2]),
          static_cast<float>(u[0] * v[1] - u[1] * v[0])};
}

}  // namespace

Soup Tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
          {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

Soup UnitCubeQuads() {
  return {{{0, 0, 0},
           {1, 0, 0},
           {1, 1, 0},
           {0, 1, 0},
           {0, 0, 1},
           {1, 0, 1},
           {1, 1, 1},
           {0, 1, 1}},
          {{0, 3, 2, 1},
           {4, 5, 6, 7},
           {0, 1, 5, 4},
           {1, 2, 6, 5},
           {2, 3, 7, 6},
           {3, 0, 4, 7}}};
}

Soup UnitCubeTriangles() {
  Soup quads = UnitCubeQuads();
  Soup soup{quads.vertices, {}};
  for (const auto& q : quads.faces) {
    soup.faces.push_back({q[0], q[1], q[2]});
    soup.faces.push_back({q[0], q[2], q[3]});
  }
  return soup;
}

TriangleMesh ToMesh(const Soup& soup, const std::string& name) {
  TriangleMesh mesh;
  mesh.name = name;
  mesh.vertices.resize(static_cast<Eigen::Index>(soup.vertices.size()), 3);
  for (size_t v = 0; v < soup.vertices.size(); ++v) {
    for (int c = 0; c < 3; ++c) mesh.vertices(v, c) = soup.vertices[v][c];
  }
  mesh.faces.resize(static_cast<Eigen::Index>(soup.faces.size()), 3);
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    if (soup.faces[f].size() != 3) throw std::invalid_argument("ToMesh: not a triangle");
    for (int c = 0; c < 3; ++c) mesh.faces(f, c) = soup.faces[f][c];
  }
  return mesh;
}

std::string ToOff(const Soup& soup) {
  std::string out = "OFF\n" + std::to_string(soup.vertices.size()) + " " +
                    std::to_string(soup.faces.size()) + " 0\n";
  for (const auto& v : soup.vertices) {
    out += Number(v[0]) + " " + Number(v[1]) + " " + Number(v[2]) + "\n";
  }
  for (const auto& f : soup.faces) {
    absl::StrAppend(&out, f.size());
    for (int id : f) absl::StrAppend(&out, " ", id);
    out += "\n";
  }
  return out;
}

std::string ToObj(const Soup& soup) {
  std::string out = "# cmaps test\n";
  for (const auto& v : soup.vertices) {
    out += "v " + Number(v[0]) + " " + Number(v[1]) + " " + Number(v[2]) + "\n";
  }
  for (const auto& f : soup.faces) {
    out += "f";
    for (int id : f) absl::StrAppend(&out, " ", id + 1);
    out += "\n";
  }
  return out;
}

std::string ToPly(const Soup& soup, PlyEncoding encoding, const PlyTypes& types) {
  const bool ascii = encoding == PlyEncoding::kAscii;
  const bool big = encoding == PlyEncoding::kBigEndian;
  std::string out = "ply\nformat ";
  out += ascii ? "ascii" : big ? "binary_big_endian" : "binary_little_endian";
  out += " 1.0\ncomment cmaps test\nelement vertex " +
         std::to_string(soup.vertices.size()) + "\nproperty " + types.coordinate +
         " x\nproperty " + types.coordinate + " y\nproperty " + types.coordinate +
         " z\nelement face " + std::to_string(soup.faces.size()) + "\nproperty list " +
         types.count + " " + types.index + " vertex_indices\nend_header\n";
  for (const auto& v : soup.vertices) {
    for (int c = 0; c < 3; ++c) {
      out += ascii ? Number(v[c]) + (c < 2 ? " " : "\n")
                   : PlyBinary(types.coordinate, v[c], big);
    }
  }
  for (const auto& f : soup.faces) {
    if (ascii) {
      absl::StrAppend(&out, f.size());
      for (int id : f) absl::StrAppend(&out, " ", id);
      out += "\n";
    } else {
      out += PlyBinary(types.count, static_cast<double>(f.size()), big);
      for (int id : f) out += PlyBinary(types.index, id, big);
    }
  }
  return out;
}

std::string ToStlAscii(const Soup& soup) {
  std::string out = "solid cmaps_test\n";
  for (const auto& f : soup.faces) {
    if (f.size() != 3) throw std::invalid_argument("ToStlAscii: not a triangle");
    const auto n = Normal(soup, f);
    out += "  facet normal " + Number(n[0]) + " " + Number(n[1]) + " " + Number(n[2]) +
           "\n    outer loop\n";
    for (int id : f) {
      const auto& v = soup.vertices[id];
      out +=
          "      vertex " + Number(v[0]) + " " + Number(v[1]) + " " + Number(v[2]) + "\n";
    }
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid cmaps_test\n";
}

std::string ToStlBinary(const Soup& soup, const std::string& header) {
  std::string out = header.substr(0, 80);
  out.resize(80, ' ');
  const uint32_t n = static_cast<uint32_t>(soup.faces.size());
  out += LittleEndianBytes(&n, 4);
  for (const auto& f : soup.faces) {
    if (f.size() != 3) throw std::invalid_argument("ToStlBinary: not a triangle");
    for (float c : Normal(soup, f)) out += LittleEndianBytes(&c, 4);
    for (int id : f) {
      for (double c : soup.vertices[id]) {
        const float value = static_cast<float>(c);
        out += LittleEndianBytes(&value, 4);
      }
    }
    out += std::string(2, '\0');
  }
  return out;
}

void ExpectMeshIs(const TriangleMesh& mesh, const Soup& soup) {
  ASSERT_EQ(mesh.num_vertices(), static_cast<int>(soup.vertices.size()));
  ASSERT_EQ(mesh.num_faces(), static_cast<int>(soup.faces.size()));
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(mesh.vertices(v, c), soup.vertices[v][c])
          << "vertex " << v << " axis " << c;
    }
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    ASSERT_EQ(soup.faces[f].size(), 3u);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(mesh.faces(f, c), soup.faces[f][c]) << "face " << f << " corner " << c;
    }
  }
}

std::string LittleEndianBytes(const void* value, int size) {
  std::string bytes(static_cast<const char*>(value), size);
  if constexpr (std::endian::native == std::endian::big) {
    std::reverse(bytes.begin(), bytes.end());
  }
  return bytes;
}

std::string BigEndianBytes(const void* value, int size) {
  std::string bytes(static_cast<const char*>(value), size);
  if constexpr (std::endian::native == std::endian::little) {
    std::reverse(bytes.begin(), bytes.end());
  }
  return bytes;
}

std::filesystem::path TestDir() {
  const ::testing::TestInfo* info =
      ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "cmaps_mesh";
  if (info != nullptr) {
    dir /= std::string(info->test_suite_name()) + "." + info->name();
  }
  static std::filesystem::path last;
  if (dir != last) {  // fresh once per test
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    last = dir;
  }
  return dir;
}

std::filesystem::path WriteFile(const std::string& name, const std::string& bytes) {
  const std::filesystem::path path = TestDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path;
}

absl::StatusOr<TriangleMesh> LoadBytes(const std::string& name, const std::string& bytes,
                                       MeshReport* report) {
  return LoadMesh(WriteFile(name, bytes), {}, report);
}

void ExpectRefused(const absl::StatusOr<TriangleMesh>& result, const std::string& file,
                   const std::string& part) {
  ASSERT_FALSE(result.ok()) << "expected an error containing: " << part;
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument)
      << result.status();
  EXPECT_THAT(std::string(result.status().message()), ::testing::StartsWith(file + ": "));
  EXPECT_THAT(std::string(result.status().message()), ::testing::HasSubstr(part));
}

}  // namespace cmaps::test
