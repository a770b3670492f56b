// STL input through LoadMesh: binary and ascii, corner merging (ids in order of first
// appearance), and every refusal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::ExpectRefused;
using test::LoadBytes;

// The cube as STL stores it (36 corners), and as cmaps should number it: vertices in
// order of first appearance in the face list, written out by hand.
test::Soup CubeInStlOrder() {
  // Faces of UnitCubeTriangles: (0 3 2) (0 2 1) (4 5 6) (4 6 7) (0 1 5) (0 5 4)
  // (1 2 6) (1 6 5) (2 3 7) (2 7 6) (3 0 4) (3 4 7); first appearances: 0 3 2 1 4 5 6 7.
  return {{{0, 0, 0},
           {0, 1, 0},
           {1, 1, 0},
           {1, 0, 0},
           {0, 0, 1},
           {1, 0, 1},
           {1, 1, 1},
           {0, 1, 1}},
          {{0, 1, 2},
           {0, 2, 3},
           {4, 5, 6},
           {4, 6, 7},
           {0, 3, 5},
           {0, 5, 4},
           {3, 2, 6},
           {3, 6, 5},
           {2, 1, 7},
           {2, 7, 6},
           {1, 0, 4},
           {1, 4, 7}}};
}

TEST(StlReaderTest, MergesCornersOfBinaryAndAsciiCubes) {
  const test::Soup cube = test::UnitCubeTriangles();
  const std::string files[] = {test::ToStlBinary(cube), test::ToStlAscii(cube),
                               test::ToStlBinary(cube, "solid but binary")};
  const char* formats[] = {"stl binary", "stl ascii", "stl binary"};
  for (int i = 0; i < 3; ++i) {
    MeshReport report;
    const auto mesh = LoadBytes("cube.stl", files[i], &report);
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    test::ExpectMeshIs(*mesh, CubeInStlOrder());
    EXPECT_EQ(report.format, formats[i]);
    EXPECT_EQ(report.stl_corners_merged, 36 - 8);
    // Merged corners make the surface watertight and connected.
    EXPECT_EQ(report.boundary_edges, 0);
    EXPECT_EQ(report.num_components, 1);
    EXPECT_EQ(report.inconsistently_oriented_edges, 0);
    EXPECT_DOUBLE_EQ(report.surface_area, 6.0);
  }
}

TEST(StlReaderTest, NegativeZeroIsTheSamePosition) {
  test::Soup soup = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, -0.0}, {0, -1, 0}},
                     {{0, 1, 2}, {3, 4, 1}}};
  MeshReport report;
  const auto mesh = LoadBytes("zero.stl", test::ToStlAscii(soup), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->num_vertices(), 4);
  EXPECT_EQ(mesh->faces(1, 0), 0);
  EXPECT_EQ(report.stl_corners_merged, 2);
}

TEST(StlReaderTest, AcceptsUppercaseSeveralSolidsPolygonLoopsAndOneLineFacets) {
  const std::string text =
      "SOLID one\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 "
      "0\n"
      "ENDLOOP\nENDFACET\nENDSOLID one\n"
      "solid two\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 2 0 0\n"
      "vertex 2 1 0\nvertex 1 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 0 1 endloop "
      "endfacet\n"
      "endsolid\n";
  MeshReport report;
  const auto mesh = LoadBytes("multi.stl", text, &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(
      *mesh,
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {0, 0, 1}},
       {{0, 1, 2}, {1, 3, 4}, {1, 4, 5}, {0, 1, 6}}});
  EXPECT_EQ(report.polygons_triangulated, 1);
}

TEST(StlReaderTest, DegenerateTrianglesAreRemovedAndCounted) {
  // A triangle whose corners merge (two equal positions), and a flat one.
  test::Soup soup = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0}},
                     {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}}};
  MeshReport report;
  const auto mesh = LoadBytes("degen.stl", test::ToStlBinary(soup), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->num_faces(), 1);
  EXPECT_EQ(report.degenerate_faces_removed, 2);
  EXPECT_EQ(report.input_faces, 3);
}

TEST(StlReaderTest, RefusesTruncatedAndHugeBinaryFiles) {
  std::string cube = test::ToStlBinary(test::UnitCubeTriangles());
  cube.resize(cube.size() - 10);
  ExpectRefused(
      LoadBytes("cut.stl", cube), "cut.stl",
      "binary STL header declares 12 triangles (684 bytes) but the file has 674 bytes");
  std::string huge = test::ToStlBinary(test::UnitCubeTriangles(), "solid huge");
  const uint32_t count = 2147483648u;
  huge.replace(80, 4, test::LittleEndianBytes(&count, 4));
  ExpectRefused(
      LoadBytes("huge.stl", huge), "huge.stl",
      "binary STL header declares 2147483648 triangles (107374182484 bytes) but the "
      "file has 684 bytes; not ascii STL either");
  ExpectRefused(LoadBytes("short.stl", "abc"), "short.stl", "too short for the 84-byte");
}

TEST(StlReaderTest, RefusesNonFiniteCorners) {
  test::Soup soup = test::UnitCubeTriangles();
  soup.vertices[6][2] = std::numeric_limits<double>::quiet_NaN();
  // Vertex 6 is first used by face 2, corner 2: corner number 8.
  ExpectRefused(LoadBytes("nan.stl", test::ToStlBinary(soup)), "nan.stl",
                "triangle 2: corner 8 has a non-finite coordinate");
  ExpectRefused(LoadBytes("nana.stl", test::ToStlAscii(soup)), "nana.stl",
                "corner 8 has a non-finite coordinate");
  soup.vertices[6][2] = std::numeric_limits<double>::infinity();
  ExpectRefused(LoadBytes("inf.stl", test::ToStlBinary(soup)), "inf.stl",
                "corner 8 has a non-finite coordinate (1 1 inf)");
}

TEST(StlReaderTest, RefusesBadAsciiAndGarbage) {
  const std::string facet_start = "solid x\nfacet normal 0 0 1\nouter loop\n";
  ExpectRefused(LoadBytes("nonormal.stl", "solid x\nfacet 0 0 1\nouter loop\n"),
                "nonormal.stl", "line 2: expected \"normal\", found '0'");
  ExpectRefused(LoadBytes("noloop.stl", "solid x\nfacet normal 0 0 1\nvertex 0 0 0\n"),
                "noloop.stl", "line 3: expected \"outer\", found 'vertex'");
  ExpectRefused(LoadBytes("noend.stl", facet_start + "vertex 0 0 0\nvertex 1 0 0\n"),
                "noend.stl",
                "expected \"vertex\" or \"endloop\", found the end of the file");
  ExpectRefused(LoadBytes("coord.stl", facet_start + "vertex 0 0\nvertex 1 0 0\n"),
                "coord.stl", "line 4: expected a coordinate, found the line end");
  ExpectRefused(LoadBytes("two.stl", facet_start + "vertex 0 0 0\nvertex 1 0 0\nendloop\n"
                                                   "endfacet\nendsolid\n"),
                "two.stl", "face 0 has 2 vertices");
  ExpectRefused(LoadBytes("words.stl", "solid x\nthis is not stl\n"), "words.stl",
                "expected \"facet\" or \"endsolid\", found 'this'");
  ExpectRefused(LoadBytes("nofacet.stl", "solid x\nendsolid x\n"), "nofacet.stl",
                "no faces");
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 7919 + 3) % 256);
  ExpectRefused(LoadBytes("garbage.stl", bytes), "garbage.stl",
                "binary STL header declares");
  ExpectRefused(LoadBytes("empty.stl", ""), "empty.stl", "the file is empty");
}

}  // namespace
}  // namespace cmaps
