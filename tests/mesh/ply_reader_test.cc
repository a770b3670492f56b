// PLY input through LoadMesh: the three encodings, every scalar type, skipped elements
// and properties, and every refusal. Files come from the test writer or are built
// byte by byte here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::ExpectRefused;
using test::LoadBytes;
using test::PlyEncoding;
using test::PlyTypes;

// Coordinates exact in every type the tests use (float, and small integers).
test::Soup ExactTetrahedron() {
  test::Soup soup = test::Tetrahedron();
  soup.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  return soup;
}

const char* EncodingName(PlyEncoding e) {
  return e == PlyEncoding::kAscii          ? "ply ascii"
         : e == PlyEncoding::kLittleEndian ? "ply binary_little_endian"
                                           : "ply binary_big_endian";
}

TEST(PlyReaderTest, ReadsEveryEncodingAndType) {
  const PlyTypes types[] = {
      {"float", "uchar", "int"},    {"double", "uchar", "uint"},
      {"float32", "int", "int32"},  {"float64", "uint8", "uint16"},
      {"short", "ushort", "short"}, {"uchar", "char", "uchar"},
      {"int", "uint", "int"},       {"uint16", "uint32", "int8"},
  };
  for (PlyEncoding encoding :
       {PlyEncoding::kAscii, PlyEncoding::kLittleEndian, PlyEncoding::kBigEndian}) {
    for (const PlyTypes& t : types) {
      SCOPED_TRACE(absl::StrCat(EncodingName(encoding), " ", t.coordinate, " ", t.count,
                                " ", t.index));
      MeshReport report;
      const auto mesh =
          LoadBytes("tet.ply", test::ToPly(ExactTetrahedron(), encoding, t), &report);
      ASSERT_TRUE(mesh.ok()) << mesh.status();
      test::ExpectMeshIs(*mesh, ExactTetrahedron());
      EXPECT_EQ(report.format, EncodingName(encoding));
      EXPECT_EQ(mesh->name, "tet");
    }
  }
}

TEST(PlyReaderTest, DoublesAreKeptExactly) {
  test::Soup soup = test::Tetrahedron();
  soup.vertices[1] = {0.1, 1.0 / 3.0, 1e-7};
  for (PlyEncoding encoding :
       {PlyEncoding::kAscii, PlyEncoding::kLittleEndian, PlyEncoding::kBigEndian}) {
    const auto mesh = LoadBytes("d.ply", test::ToPly(soup, encoding, {"double"}));
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    test::ExpectMeshIs(*mesh, soup);
  }
}

TEST(PlyReaderTest, QuadsAreFanTriangulated) {
  for (PlyEncoding encoding : {PlyEncoding::kAscii, PlyEncoding::kBigEndian}) {
    MeshReport report;
    const auto mesh =
        LoadBytes("cube.ply", test::ToPly(test::UnitCubeQuads(), encoding), &report);
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    test::ExpectMeshIs(*mesh, test::UnitCubeTriangles());
    EXPECT_EQ(report.input_faces, 6);
    EXPECT_EQ(report.polygons_triangulated, 6);
    EXPECT_DOUBLE_EQ(report.surface_area, 6.0);
  }
}

// A header with properties and elements cmaps skips, in ascii.
const char kRichAsciiPly[] =
    "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\n"
    "element vertex 3\r\nproperty float nx\r\nproperty float x\r\nproperty uchar red\r\n"
    "property float y\r\nproperty list uchar float extra\r\nproperty float z\r\n"
    "element edge 2\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
    "element face 1\r\nproperty uchar flags\r\nproperty list uchar int vertex_index\r\n"
    "property list uchar float texcoord\r\n"
    "element nothing 1000000000000\r\n"
    "element material 1\r\nproperty float shine\r\nend_header\r\n"
    "9 0 255 0 2 1.5 2.5 0\r\n9 1 255 0 0 0\r\n9 0 255 1 1 7 0\r\n"
    "0 1\r\n1 2\r\n"
    "7 3 0 1 2 6 0 0 1 0 0 1\r\n"
    "0.5\r\n";

TEST(PlyReaderTest, SkipsOtherPropertiesAndElements) {
  const auto mesh = LoadBytes("rich.ply", kRichAsciiPly);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}});
}

TEST(PlyReaderTest, SkipsOtherPropertiesAndElementsInBinary) {
  auto le = [](auto value) { return test::LittleEndianBytes(&value, sizeof(value)); };
  std::string ply =
      "ply\nformat binary_little_endian 1.0\n"
      "element vertex 3\nproperty double x\nproperty list ushort short extra\n"
      "property double y\nproperty double z\nproperty uchar red\n"
      "element face 1\nproperty list uint uint vertex_indices\nproperty ushort flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const double xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (const auto& v : xyz) {
    ply += le(v[0]) + le(uint16_t{2}) + le(int16_t{-5}) + le(int16_t{6}) + le(v[1]) +
           le(v[2]) + le(uint8_t{200});
  }
  ply += le(uint32_t{3}) + le(uint32_t{0}) + le(uint32_t{1}) + le(uint32_t{2}) +
         le(uint16_t{9});
  ply += le(int32_t{0}) + le(int32_t{1});
  const auto mesh = LoadBytes("richb.ply", ply);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}});
}

TEST(PlyReaderTest, FaceElementMayComeFirst) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  const auto mesh = LoadBytes("first.ply", ply);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{2, 1, 0}}});
}

TEST(PlyReaderTest, RefusesGarbageAndBadHeaders) {
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 7919 + 13) % 256);
  ExpectRefused(LoadBytes("garbage.ply", bytes), "garbage.ply", "not a PLY file");
  ExpectRefused(LoadBytes("empty.ply", ""), "empty.ply", "the file is empty");
  ExpectRefused(LoadBytes("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                "noend.ply", "no end_header line");
  const std::string start = "ply\nformat ascii 1.0\n";
  ExpectRefused(
      LoadBytes("fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"),
      "fmt.ply", "header line 2: unknown format 'binary_middle_endian'");
  ExpectRefused(LoadBytes("nofmt.ply", "ply\nelement vertex 0\nend_header\n"),
                "nofmt.ply", "no format line");
  ExpectRefused(LoadBytes("type.ply",
                          start + "element vertex 1\nproperty float128 x\nend_header\n"),
                "type.ply", "header line 4: expected \"property <type> <name>\"");
  ExpectRefused(LoadBytes("count.ply", start + "element vertex 99999999999999999999\n"
                                               "end_header\n"),
                "count.ply", "header line 3: expected \"element <name> <count>\"");
  ExpectRefused(LoadBytes("kw.ply", start + "elephant vertex 3\nend_header\n"), "kw.ply",
                "unknown keyword 'elephant'");
  ExpectRefused(LoadBytes("prop.ply", start + "property float x\nend_header\n"),
                "prop.ply", "property before any element");
  ExpectRefused(LoadBytes("fcount.ply", start + "element face 1\nproperty list float int "
                                                "vertex_indices\nend_header\n"),
                "fcount.ply", "expected \"property <type> <name>\" or \"property list");
}

TEST(PlyReaderTest, RefusesMissingElementsAndProperties) {
  const std::string start = "ply\nformat ascii 1.0\n";
  const std::string vertex =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string data = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ExpectRefused(LoadBytes("nov.ply", start + face + data), "nov.ply",
                "no vertex element");
  ExpectRefused(
      LoadBytes("nof.ply", start + vertex + "end_header\n0 0 0\n1 0 0\n0 1 0\n"),
      "nof.ply", "no face element (a point cloud");
  ExpectRefused(LoadBytes("noz.ply", start +
                                         "element vertex 3\nproperty float x\n"
                                         "property float y\n" +
                                         face + data),
                "noz.ply", "lacks property x, y or z");
  ExpectRefused(LoadBytes("noidx.ply", start + vertex +
                                           "element face 1\nproperty list "
                                           "uchar int corners\n" +
                                           data),
                "noidx.ply", "lacks a vertex_indices list");
  ExpectRefused(LoadBytes("fidx.ply", start + vertex +
                                          "element face 1\nproperty list "
                                          "uchar float vertex_indices\n" +
                                          data),
                "fidx.ply", "not a list of integers");
  ExpectRefused(LoadBytes("two.ply", start + vertex + vertex + face + data), "two.ply",
                "two \"vertex\" elements");
  ExpectRefused(LoadBytes("zero.ply", start + vertex +
                                          "element face 0\nproperty list uchar "
                                          "int vertex_indices\nend_header\n"
                                          "0 0 0\n1 0 0\n0 1 0\n"),
                "zero.ply", "no faces");
}

TEST(PlyReaderTest, RefusesHeaderCountsTheFileCannotHold) {
  const std::string header_tail =
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  // StrCat, not operator+: GCC 12 -O3 reports a false -Warray-bounds on the sum.
  const std::string binary_body =
      absl::StrCat(std::string(36, '\0'), "\x03", std::string(12, '\0'));
  ExpectRefused(LoadBytes("huge.ply",
                          "ply\nformat binary_little_endian 1.0\n"
                          "element vertex 2147483648\n" +
                              header_tail + binary_body),
                "huge.ply",
                "header declares 2147483648 vertices but the file can hold at most 4");
  ExpectRefused(
      LoadBytes("hugea.ply", "ply\nformat ascii 1.0\nelement vertex 2147483648\n" +
                                 header_tail + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "hugea.ply", "header declares 2147483648 vertices but the file can hold at most");
  // Vertices fit, the faces do not (1 byte each at least: the list count).
  ExpectRefused(
      LoadBytes(
          "faces.ply",
          "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
          "property float y\nproperty float z\nelement face 5000\nproperty list uchar "
          "int vertex_indices\nend_header\n" +
              binary_body),
      "faces.ply", "header declares 5000 faces but the file can hold at most 13");
}

TEST(PlyReaderTest, RefusesTruncatedBodies) {
  // Cut inside the last face: the size check passes, the reader finds the end.
  for (PlyEncoding encoding : {PlyEncoding::kLittleEndian, PlyEncoding::kBigEndian}) {
    std::string ply = test::ToPly(ExactTetrahedron(), encoding);
    ply.resize(ply.size() - 5);
    // 7 bytes left for the 3 ints of face 3.
    ExpectRefused(
        LoadBytes("cut.ply", ply), "cut.ply",
        "truncated: face 3 of 4 declares a list of 3 items but only 7 bytes remain");
  }
  std::string ascii = test::ToPly(ExactTetrahedron(), PlyEncoding::kAscii);
  ascii.resize(ascii.size() - 4);  // "3 1 2 3\n" -> "3 1 "
  ExpectRefused(LoadBytes("cuta.ply", ascii), "cuta.ply",
                "truncated: the file ends in face 3 of 4");
  // Cut inside the vertices: refused from the size.
  std::string binary = test::ToPly(ExactTetrahedron(), PlyEncoding::kLittleEndian);
  binary.resize(binary.find("end_header\n") + 11 + 40);
  ExpectRefused(LoadBytes("cutv.ply", binary), "cutv.ply",
                "header declares 4 vertices but the file can hold at most 3");
}

TEST(PlyReaderTest, RefusesHugeAndNegativeListSizes) {
  auto le = [](auto value) { return test::LittleEndianBytes(&value, sizeof(value)); };
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list ";
  const std::string vertices = std::string(12, '\0') + le(1.0f) + le(0.0f) + le(0.0f) +
                               le(0.0f) + le(1.0f) + le(0.0f);
  ExpectRefused(
      LoadBytes("list.ply", head + "uint int vertex_indices\nend_header\n" + vertices +
                                le(uint32_t{4000000000u}) + le(int32_t{0}) +
                                le(int32_t{1}) + le(int32_t{2})),
      "list.ply",
      "truncated: face 0 of 1 declares a list of 4000000000 items but only 12 bytes "
      "remain");
  ExpectRefused(LoadBytes("neg.ply", head + "int int vertex_indices\nend_header\n" +
                                         vertices + le(int32_t{-1}) + le(int32_t{0})),
                "neg.ply", "face 0: negative list size -1");
}

TEST(PlyReaderTest, RefusesNonFiniteCoordinates) {
  test::Soup soup = ExactTetrahedron();
  soup.vertices[2][1] = std::numeric_limits<double>::quiet_NaN();
  for (PlyEncoding encoding :
       {PlyEncoding::kAscii, PlyEncoding::kLittleEndian, PlyEncoding::kBigEndian}) {
    for (const char* type : {"float", "double"}) {
      ExpectRefused(LoadBytes("nan.ply", test::ToPly(soup, encoding, {type})), "nan.ply",
                    "vertex 2 has a non-finite coordinate");
    }
  }
  soup.vertices[2][1] = -std::numeric_limits<double>::infinity();
  ExpectRefused(LoadBytes("inf.ply", test::ToPly(soup, PlyEncoding::kAscii)), "inf.ply",
                "vertex 2 has a non-finite coordinate (0 -inf 0)");
  ExpectRefused(LoadBytes("inff.ply", test::ToPly(soup, PlyEncoding::kBigEndian)),
                "inff.ply", "vertex 2 has a non-finite coordinate (0 -inf 0)");
  std::string word = test::ToPly(ExactTetrahedron(), PlyEncoding::kAscii);
  word[word.find("end_header\n") + 11] = 'x';
  ExpectRefused(LoadBytes("word.ply", word), "word.ply",
                "vertex 0: line 11: 'x' is not a number");
}

TEST(PlyReaderTest, RefusesBadFaceIndices) {
  test::Soup soup = ExactTetrahedron();
  soup.faces[1] = {0, 1, 4};
  ExpectRefused(LoadBytes("range.ply", test::ToPly(soup, PlyEncoding::kLittleEndian)),
                "range.ply", "face 1 references vertex 4 but the file has 4 vertices");
  soup.faces[1] = {0, -1, 3};
  ExpectRefused(LoadBytes("neg.ply", test::ToPly(soup, PlyEncoding::kBigEndian)),
                "neg.ply", "face 1 has a negative vertex id -1");
  soup.faces[1] = {0, 1, 3};
  std::string big =
      test::ToPly(soup, PlyEncoding::kLittleEndian, {"float", "uchar", "uint"});
  const uint32_t huge = 4000000000u;
  big.replace(big.size() - 4, 4, test::LittleEndianBytes(&huge, 4));
  ExpectRefused(LoadBytes("big.ply", big), "big.ply",
                "face 3 references vertex 4000000000");
  soup.faces[0] = {0, 1};
  ExpectRefused(LoadBytes("two.ply", test::ToPly(soup, PlyEncoding::kAscii)), "two.ply",
                "face 0 has 2 vertices (a face needs at least 3)");
}

TEST(PlyReaderTest, RefusesTrailingDataAndNulInAscii) {
  const std::string binary = test::ToPly(ExactTetrahedron(), PlyEncoding::kLittleEndian);
  ExpectRefused(LoadBytes("tail.ply", binary + "xyz"), "tail.ply",
                "unexpected data after the last element");
  const std::string ascii = test::ToPly(ExactTetrahedron(), PlyEncoding::kAscii);
  ExpectRefused(LoadBytes("taila.ply", ascii + "3 0 1 2\n"), "taila.ply",
                "unexpected data after the last element");
  ExpectRefused(LoadBytes("nul.ply", ascii + std::string(1, '\0')), "nul.ply",
                "NUL byte at offset");
}

}  // namespace
}  // namespace cmaps
