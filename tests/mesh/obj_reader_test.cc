// OBJ input through LoadMesh: corner syntaxes, relative indices, ignored statements,
// continuation lines, and every refusal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::ExpectRefused;
using test::LoadBytes;

const test::Soup kTriangle = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};

TEST(ObjReaderTest, ReadsWhatTheWriterWrote) {
  MeshReport report;
  const auto mesh = LoadBytes("cube.obj", test::ToObj(test::UnitCubeQuads()), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, test::UnitCubeTriangles());
  EXPECT_EQ(mesh->name, "cube");
  EXPECT_EQ(report.format, "obj");
  EXPECT_EQ(report.input_faces, 6);
  EXPECT_EQ(report.polygons_triangulated, 6);
  EXPECT_DOUBLE_EQ(report.surface_area, 6.0);
}

TEST(ObjReaderTest, AcceptsCornerSyntaxesAndIgnoredStatements) {
  const std::string variants[] = {
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1 2/2/2 3/3/3\n",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//4 2//5 3//6\n",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/7 2/8 3/9\n",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n",               // relative
      "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 0.5 0.5 0.5\nf 1 2 3\n",  // w, colours
      "# header\nmtllib /nonexistent/file.mtl\no thing\ng group\ns 1\nusemtl red\n"
      "v 0 0 0 # first\nvt 0 0\nvn 0 0 1\nv 1 0 0\n\nv 0 1 0\nl 1 2\np 1\n"
      "f 1 2 3 # the face\n",                                  // ignored statements
      "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",          // CRLF
      "v 0 0 0\nv 1 \\\n0 0\nv 0 1 0\nf 1 \\\n 2 \\\r\n 3\n",  // continuation lines
      "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",                  // forward references
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3",                    // no final newline
  };
  for (const std::string& text : variants) {
    const auto mesh = LoadBytes("variant.obj", text);
    ASSERT_TRUE(mesh.ok()) << mesh.status() << "\n" << text;
    test::ExpectMeshIs(*mesh, kTriangle);
  }
}

TEST(ObjReaderTest, RelativeIndicesCountFromTheVerticesSoFar) {
  // The second face's -1 is vertex 4 (the 4th defined), not the last of the file.
  const auto mesh = LoadBytes("rel.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf 2 -1 3\n"
                              "v 5 5 5\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 5}},
                             {{0, 1, 2}, {1, 3, 2}}});
}

TEST(ObjReaderTest, RefusesGarbageAndEmptyFiles) {
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 7919 + 5) % 256);
  ExpectRefused(LoadBytes("garbage.obj", bytes), "garbage.obj", "NUL byte");
  ExpectRefused(LoadBytes("words.obj", "hello world\nthis is not a mesh\n"), "words.obj",
                "no \"v\" or \"f\" statement");
  ExpectRefused(LoadBytes("empty.obj", ""), "empty.obj", "the file is empty");
  ExpectRefused(LoadBytes("points.obj", "v 0 0 0\nv 1 0 0\n"), "points.obj", "no faces");
}

TEST(ObjReaderTest, RefusesBadVertices) {
  ExpectRefused(LoadBytes("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "nan.obj",
                "line 2: vertex 1 has a non-finite coordinate");
  ExpectRefused(LoadBytes("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n"),
                "inf.obj", "line 3: vertex 2 has a non-finite coordinate");
  ExpectRefused(LoadBytes("short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), "short.obj",
                "line 2: vertex 1 has fewer than 3 coordinates");
  ExpectRefused(LoadBytes("word.obj", "v 0 0 0\nv 1 zero 0\n"), "word.obj",
                "line 2: vertex 1: 'zero' is not a number");
}

TEST(ObjReaderTest, RefusesBadFaces) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  ExpectRefused(
      LoadBytes("range.obj", v + "f 1 2 4\n"), "range.obj",
      "face 0 references vertex 3 but the file has 3 vertices (ids are 0-based)");
  ExpectRefused(LoadBytes("zero.obj", v + "f 0 1 2\n"), "zero.obj",
                "line 4: face 0: '0' is not a vertex reference");
  ExpectRefused(
      LoadBytes("rel.obj", v + "f -4 1 2\n"), "rel.obj",
      "line 4: face 0: relative index -4 but only 3 vertices are defined so far");
  ExpectRefused(LoadBytes("word.obj", v + "f 1 2 x\n"), "word.obj",
                "line 4: face 0: 'x' is not a vertex reference");
  ExpectRefused(LoadBytes("slash.obj", v + "f 1 /2 3\n"), "slash.obj",
                "'/2' is not a vertex reference");
  ExpectRefused(LoadBytes("two.obj", v + "f 1 2\n"), "two.obj",
                "line 4: face 0 has 2 vertices (a face needs at least 3)");
  ExpectRefused(LoadBytes("huge.obj", v + "f 1 2 99999999999999\n"), "huge.obj",
                "references vertex 99999999999998");
  ExpectRefused(LoadBytes("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), "flat.obj",
                "all 1 faces are degenerate");
}

}  // namespace
}  // namespace cmaps
