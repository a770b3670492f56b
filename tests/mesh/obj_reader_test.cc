// OBJ input through LoadMesh: corner syntaxes, relative indices, ignored statements,
// continuation lines, and every refusal.
#include <string>

#include "cmaps/mesh/mesh_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "mesh/mesh_files.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

absl::StatusOr<TriangleMesh> LoadText(const std::string& name, const std::string& text,
                                      MeshReport* report = nullptr) {
  return LoadMesh(testing::WriteFile(name, text), {}, report);
}

void ExpectRefused(const absl::StatusOr<TriangleMesh>& result, const std::string& file,
                   const std::string& part) {
  ASSERT_FALSE(result.ok()) << "expected an error containing: " << part;
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument)
      << result.status();
  EXPECT_THAT(std::string(result.status().message()), StartsWith(file + ": "));
  EXPECT_THAT(std::string(result.status().message()), HasSubstr(part));
}

const testing::Soup kTriangle = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};

TEST(ObjReaderTest, ReadsWhatTheWriterWrote) {
  MeshReport report;
  const auto mesh =
      LoadText("cube.obj", testing::ToObj(testing::UnitCubeQuads()), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  testing::ExpectMeshIs(*mesh, testing::UnitCubeTriangles());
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
    const auto mesh = LoadText("variant.obj", text);
    ASSERT_TRUE(mesh.ok()) << mesh.status() << "\n" << text;
    testing::ExpectMeshIs(*mesh, kTriangle);
  }
}

TEST(ObjReaderTest, RelativeIndicesCountFromTheVerticesSoFar) {
  // The second face's -1 is vertex 4 (the 4th defined), not the last of the file.
  const auto mesh = LoadText("rel.obj",
                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf 2 -1 3\n"
                             "v 5 5 5\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  testing::ExpectMeshIs(*mesh, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 5}},
                                {{0, 1, 2}, {1, 3, 2}}});
}

TEST(ObjReaderTest, RefusesGarbageAndEmptyFiles) {
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 7919 + 5) % 256);
  ExpectRefused(LoadText("garbage.obj", bytes), "garbage.obj", "NUL byte");
  ExpectRefused(LoadText("words.obj", "hello world\nthis is not a mesh\n"), "words.obj",
                "no \"v\" or \"f\" statement");
  ExpectRefused(LoadText("empty.obj", ""), "empty.obj", "the file is empty");
  ExpectRefused(LoadText("points.obj", "v 0 0 0\nv 1 0 0\n"), "points.obj", "no faces");
}

TEST(ObjReaderTest, RefusesBadVertices) {
  ExpectRefused(LoadText("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "nan.obj",
                "line 2: vertex 1 has a non-finite coordinate");
  ExpectRefused(LoadText("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n"), "inf.obj",
                "line 3: vertex 2 has a non-finite coordinate");
  ExpectRefused(LoadText("short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), "short.obj",
                "line 2: vertex 1 has fewer than 3 coordinates");
  ExpectRefused(LoadText("word.obj", "v 0 0 0\nv 1 zero 0\n"), "word.obj",
                "line 2: vertex 1: 'zero' is not a number");
}

TEST(ObjReaderTest, RefusesBadFaces) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  ExpectRefused(
      LoadText("range.obj", v + "f 1 2 4\n"), "range.obj",
      "face 0 references vertex 3 but the file has 3 vertices (ids are 0-based)");
  ExpectRefused(LoadText("zero.obj", v + "f 0 1 2\n"), "zero.obj",
                "line 4: face 0: '0' is not a vertex reference");
  ExpectRefused(
      LoadText("rel.obj", v + "f -4 1 2\n"), "rel.obj",
      "line 4: face 0: relative index -4 but only 3 vertices are defined so far");
  ExpectRefused(LoadText("word.obj", v + "f 1 2 x\n"), "word.obj",
                "line 4: face 0: 'x' is not a vertex reference");
  ExpectRefused(LoadText("slash.obj", v + "f 1 /2 3\n"), "slash.obj",
                "'/2' is not a vertex reference");
  ExpectRefused(LoadText("two.obj", v + "f 1 2\n"), "two.obj",
                "line 4: face 0 has 2 vertices (a face needs at least 3)");
  ExpectRefused(LoadText("huge.obj", v + "f 1 2 99999999999999\n"), "huge.obj",
                "references vertex 99999999999998");
  ExpectRefused(LoadText("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), "flat.obj",
                "all 1 faces are degenerate");
}

}  // namespace
}  // namespace cmaps
