// ReadPlyVertexProperties and ListPlyVertexProperties against PLY files written by
// hand here (every scalar type, the three encodings), against the mesh reader on the
// test writer's files, and every refusal: missing or list properties, truncated
// bodies, counts the file cannot hold (refused before any allocation from them).
#include "cmaps/mesh/ply_properties.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/mesh/mesh_io.h"
#include "testing/largest_allocation.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// EXPECTs an error of `code` whose message starts with "<file>: " and holds `part`.
template <typename T>
void ExpectError(const absl::StatusOr<T>& result, absl::StatusCode code,
                 const std::string& file, const std::string& part) {
  ASSERT_FALSE(result.ok()) << "expected an error holding: " << part;
  EXPECT_EQ(result.status().code(), code) << result.status();
  const std::string message(result.status().message());
  EXPECT_THAT(message, StartsWith(file + ": "));
  EXPECT_THAT(message, HasSubstr(part));
}

template <typename T>
void ExpectRefused(const absl::StatusOr<T>& result, const std::string& file,
                   const std::string& part) {
  ExpectError(result, absl::StatusCode::kInvalidArgument, file, part);
}

// One property of each scalar type, in this order, and the two vertices' values: the
// extremes of the integer types and floats that are not exact in fewer bits.
constexpr const char* kTypeNames[] = {"char", "uchar", "short", "ushort",
                                      "int",  "uint",  "float", "double"};
const std::vector<std::string> kNames = {"c", "uc", "s", "us", "i", "ui", "f", "d"};

std::string Header(const char* format, int64_t vertices = 2) {
  std::string header = absl::StrCat("ply\nformat ", format, " 1.0\nelement vertex ",
                                    vertices, "\nproperty float x\n");
  for (size_t t = 0; t < kNames.size(); ++t) {
    absl::StrAppend(&header, "property ", kTypeNames[t], " ", kNames[t], "\n");
  }
  return header +
         "property list uchar int extra\n"
         "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
}

// The bytes of one binary vertex record with the values of `Expected(row)`.
template <typename Bytes>
std::string BinaryRecord(int row, Bytes bytes) {
  auto b = [&](auto value) { return bytes(&value, sizeof(value)); };
  if (row == 0) {
    return b(0.0f) + b(int8_t{-128}) + b(uint8_t{255}) + b(int16_t{-32768}) +
           b(uint16_t{65535}) + b(std::numeric_limits<int32_t>::min()) +
           b(std::numeric_limits<uint32_t>::max()) + b(0.1f) + b(1.0 / 3.0) +
           b(uint8_t{2}) + b(int32_t{7}) + b(int32_t{8});
  }
  return b(1.0f) + b(int8_t{127}) + b(uint8_t{0}) + b(int16_t{32767}) + b(uint16_t{0}) +
         b(std::numeric_limits<int32_t>::max()) + b(uint32_t{0}) + b(-2.5f) + b(-1e300) +
         b(uint8_t{0});
}

// The float written as the exact decimal of the binary files' 0.1f (ascii values are
// parsed as doubles, whatever the declared type, as the mesh reader does).
const char kAsciiBody[] =
    "0 -128 255 -32768 65535 -2147483648 4294967295 0.100000001490116119384765625 "
    "0.33333333333333331 2 7 8\n"
    "1 127 0 32767 0 2147483647 0 -2.5 -1e300 0\n";

// What both records hold, as doubles; the float's value is the float nearest 0.1.
std::vector<double> Expected() {
  return {-128,
          255,
          -32768,
          65535,
          -2147483648.0,
          4294967295.0,
          static_cast<double>(0.1f),
          1.0 / 3.0,
          127,
          0,
          32767,
          0,
          2147483647.0,
          0,
          -2.5,
          -1e300};
}

std::string Face(const char* format) {
  const std::string face = "\x03";
  const uint32_t ids[3] = {0, 1, 1};
  std::string out = face;
  for (const uint32_t id : ids) {
    out += std::string(format) == "binary_big_endian" ? test::BigEndianBytes(&id, 4)
                                                      : test::LittleEndianBytes(&id, 4);
  }
  return out;
}

TEST(PlyPropertiesTest, ReadsEveryScalarTypeInEveryEncoding) {
  const std::string ascii = Header("ascii") + kAsciiBody + "3 0 1 1\n";
  const std::string le =
      Header("binary_little_endian") + BinaryRecord(0, test::LittleEndianBytes) +
      BinaryRecord(1, test::LittleEndianBytes) + Face("binary_little_endian");
  const std::string be =
      Header("binary_big_endian") + BinaryRecord(0, test::BigEndianBytes) +
      BinaryRecord(1, test::BigEndianBytes) + Face("binary_big_endian");
  for (const std::string& file : {ascii, le, be}) {
    SCOPED_TRACE(file.substr(0, 30));
    const absl::StatusOr<PlyVertexValues> read =
        ReadPlyVertexProperties(file, "dir/all.ply", kNames);
    ASSERT_TRUE(read.ok()) << read.status();
    EXPECT_EQ(read->num_vertices, 2);
    EXPECT_EQ(read->values, Expected());  // exactly: every value is a double
    using T = PlyScalarType;
    EXPECT_THAT(read->types,
                ElementsAre(T::kInt8, T::kUint8, T::kInt16, T::kUint16, T::kInt32,
                            T::kUint32, T::kFloat32, T::kFloat64));
  }
}

TEST(PlyPropertiesTest, ColumnsComeInRequestOrder) {
  const std::string ply = Header("ascii") + kAsciiBody + "3 0 1 1\n";
  const auto read = ReadPlyVertexProperties(ply, "o.ply", {"d", "uc", "x"});
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_THAT(read->values, ElementsAre(1.0 / 3.0, 255, 0, -1e300, 0, 1));
  using T = PlyScalarType;
  EXPECT_THAT(read->types, ElementsAre(T::kFloat64, T::kUint8, T::kFloat32));
}

TEST(PlyPropertiesTest, ListsTheVertexProperties) {
  const auto listed = ListPlyVertexProperties(Header("ascii"), "l.ply");
  ASSERT_TRUE(listed.ok()) << listed.status();
  ASSERT_EQ(listed->size(), 10u);
  EXPECT_EQ((*listed)[0].name, "x");
  EXPECT_EQ((*listed)[4].name, "us");
  EXPECT_EQ((*listed)[4].type, PlyScalarType::kUint16);
  EXPECT_FALSE((*listed)[4].is_list);
  EXPECT_EQ((*listed)[9].name, "extra");
  EXPECT_TRUE((*listed)[9].is_list);
  EXPECT_EQ((*listed)[9].type, PlyScalarType::kInt32);
  ExpectRefused(ListPlyVertexProperties("ply\nformat ascii 1.0\nend_header\n", "n.ply"),
                "n.ply", "no vertex element");
}

// The mesh reader (checked against OpenMesh in ply_reader_test) and this reader agree
// on the writer's files, including elements before the vertices and point clouds.
TEST(PlyPropertiesTest, AgreesWithTheMeshReader) {
  test::Soup soup = test::Tetrahedron();
  soup.vertices[1] = {0.1, 1.0 / 3.0, -1e-7};
  for (test::PlyEncoding encoding :
       {test::PlyEncoding::kAscii, test::PlyEncoding::kLittleEndian,
        test::PlyEncoding::kBigEndian}) {
    const std::string ply = test::ToPly(soup, encoding, {"double"});
    const absl::StatusOr<TriangleMesh> mesh = ParseMesh(ply, "t.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    const auto read = ReadPlyVertexProperties(ply, "t.ply", {"x", "y", "z"});
    ASSERT_TRUE(read.ok()) << read.status();
    ASSERT_EQ(read->num_vertices, mesh->vertices.rows());
    for (int v = 0; v < mesh->vertices.rows(); ++v) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(read->values[v * 3 + k], mesh->vertices(v, k));
    }
  }
  const std::string cloud =
      "ply\nformat ascii 1.0\nelement edge 1\nproperty int a\nelement vertex 2\n"
      "property uchar red\nend_header\n5\n1\n2\n";
  const auto read = ReadPlyVertexProperties(cloud, "c.ply", {"red"});
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_THAT(read->values, ElementsAre(1, 2));
}

TEST(PlyPropertiesTest, RefusesMissingListAndRepeatedProperties) {
  const std::string ply = Header("ascii") + kAsciiBody + "3 0 1 1\n";
  ExpectRefused(ReadPlyVertexProperties(ply, "m.ply", {"x", "red"}), "m.ply",
                "the vertex element has no property red");
  ExpectRefused(ReadPlyVertexProperties(ply, "l.ply", {"extra"}), "l.ply",
                "vertex property extra is a list");
  ExpectRefused(ReadPlyVertexProperties(ply, "r.ply", {"x", "f", "x"}), "r.ply",
                "vertex property x is asked for twice");
  ExpectRefused(ReadPlyVertexProperties("ply\nformat ascii 1.0\nelement face 0\n"
                                        "end_header\n",
                                        "v.ply", {"x"}),
                "v.ply", "no vertex element");
  ExpectRefused(ReadPlyVertexProperties(ply + ply, "two.ply", {"x"}), "two.ply",
                "unexpected data after the last element");
  ExpectRefused(ReadPlyVertexProperties("", "e.ply", {"x"}), "e.ply",
                "the file is empty");
}

TEST(PlyPropertiesTest, RefusesTruncatedAndMalformedBodies) {
  // The size check passes (2 bytes per ascii value), the reader finds the end.
  const std::string ascii = Header("ascii") + kAsciiBody;
  ExpectRefused(
      ReadPlyVertexProperties(ascii.substr(0, ascii.size() - 15), "a.ply", {"x"}),
      "a.ply", "truncated: the file ends in vertex 1 of 2");
  std::string word = Header("ascii") + kAsciiBody + "3 0 1 1\n";
  word[word.find("end_header\n") + 11] = 'q';
  ExpectRefused(ReadPlyVertexProperties(word, "w.ply", {"x"}), "w.ply",
                "vertex 0: line 17: 'q' is not a number");
  // Binary, cut inside the face list after the vertices.
  std::string le =
      Header("binary_little_endian") + BinaryRecord(0, test::LittleEndianBytes) +
      BinaryRecord(1, test::LittleEndianBytes) + Face("binary_little_endian");
  le.resize(le.size() - 3);
  ExpectRefused(
      ReadPlyVertexProperties(le, "b.ply", {"x"}), "b.ply",
      "truncated: face 0 of 1 declares a list of 3 items but only 9 bytes remain");
  ExpectRefused(ReadPlyVertexProperties(Header("ascii") + kAsciiBody + "3 0 1 1\n" + '\0',
                                        "n.ply", {"x"}),
                "n.ply", "NUL byte at offset");
}

TEST(PlyPropertiesTest, RefusesHugeCountsBeforeAllocating) {
  const std::string be =
      Header("binary_big_endian", 2147483648) + BinaryRecord(0, test::BigEndianBytes) +
      BinaryRecord(1, test::BigEndianBytes) + Face("binary_big_endian");
  absl::StatusOr<PlyVertexValues> read = absl::InternalError("unset");
  const size_t largest = test::LargestAllocationDuring(
      [&] { read = ReadPlyVertexProperties(be, "huge.ply", kNames); });
  // 83 bytes: a vertex takes at least 31 (30 of scalars, a list count), the face 1.
  ExpectRefused(read, "huge.ply",
                "header declares 2147483648 vertices but the file can hold at most 2");
  EXPECT_LT(largest, size_t{1} << 16);  // never sized from the header
  ExpectRefused(ReadPlyVertexProperties(
                    Header("ascii", int64_t{1} << 62) + kAsciiBody + "3 0 1 1\n",
                    "hugea.ply", {"x"}),
                "hugea.ply", "header declares 4611686018427387904 vertices");

  MeshLoadOptions few;
  few.max_vertices = 1;
  ExpectError(ReadPlyVertexProperties(Header("ascii") + kAsciiBody + "3 0 1 1\n",
                                      "few.ply", {"x"}, few),
              absl::StatusCode::kResourceExhausted, "few.ply",
              "header declares 2 vertices, more than max_vertices = 1");
  few.max_vertices = 2;
  few.max_file_bytes = 10;
  ExpectError(ReadPlyVertexProperties(Header("ascii"), "big.ply", {"x"}, few),
              absl::StatusCode::kResourceExhausted, "big.ply",
              "more than max_file_bytes = 10");
}

}  // namespace
}  // namespace cmaps
