// OFF input through LoadMesh: accepted variants, fan triangulation, and every refusal
// with its message. Expected meshes are written by hand or by the test writers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::ExpectRefused;
using test::LoadBytes;

TEST(OffReaderTest, ReadsWhatTheWriterWrote) {
  MeshReport report;
  const auto mesh = LoadBytes("tet.off", test::ToOff(test::Tetrahedron()), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, test::Tetrahedron());
  EXPECT_EQ(mesh->name, "tet");
  EXPECT_EQ(report.format, "off ascii");
  EXPECT_EQ(report.input_faces, 4);
  EXPECT_EQ(report.boundary_edges, 0);
}

TEST(OffReaderTest, QuadsAndPentagonsAreFanTriangulated) {
  MeshReport report;
  const auto mesh = LoadBytes("fan.off",
                              "OFF\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 1 0\n-1 -1 0\n"
                              "4 0 1 2 3\n5 0 3 4 5 1\n",
                              &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  // Written out by hand: (v0 vi vi+1) for each polygon.
  const test::Soup expected = {
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}, {-1, -1, 0}},
      {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 1}}};
  test::ExpectMeshIs(*mesh, expected);
  EXPECT_EQ(report.input_faces, 2);
  EXPECT_EQ(report.polygons_triangulated, 2);
}

TEST(OffReaderTest, CubeOfQuadsHasAreaSix) {
  const auto mesh = LoadBytes("cube.off", test::ToOff(test::UnitCubeQuads()));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, test::UnitCubeTriangles());
  EXPECT_DOUBLE_EQ(SurfaceArea(*mesh), 6.0);
}

TEST(OffReaderTest, AcceptsHeaderVariantsCommentsAndExtraValues) {
  const test::Soup triangle = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  const std::string variants[] = {
      "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",  // counts on the keyword line
      "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",      // no keyword
      "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",   // no edge count
      "# made by hand\nOFF # keyword\n\n3 1 0 # counts\n0 0 0\n# between\n1 0 0\n"
      "\n0 1 0   \n3 0 1 2 # face\n\n# end\n",                   // comments, blank lines
      "OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n",  // CRLF
      "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
      "3 0 1 2 0.5 0.5 0.5\n",                                          // colours
      "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n",  // normals
      "OFF\n3 1 0\n+0 0. .0\n1e0 0e5 -0\n0 1 0\n3 0 1 2",  // number forms, no final
                                                           // newline
  };
  for (const std::string& text : variants) {
    const auto mesh = LoadBytes("variant.off", text);
    ASSERT_TRUE(mesh.ok()) << mesh.status() << "\n" << text;
    test::ExpectMeshIs(*mesh, triangle);
  }
}

TEST(OffReaderTest, RefusesEmptyBlankAndGarbage) {
  ExpectRefused(LoadBytes("empty.off", ""), "empty.off", "empty");
  ExpectRefused(LoadBytes("blank.off", "\n  \n# only a comment\n"), "blank.off",
                "no OFF header");
  ExpectRefused(LoadBytes("words.off", "hello world\n"), "words.off",
                "not an OFF file: starts with 'hello'");
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 7919) % 256);
  ExpectRefused(LoadBytes("garbage.off", bytes), "garbage.off", "NUL byte");
  ExpectRefused(LoadBytes("counts.off", "OFF\nthree 1 0\n"), "counts.off", "counts");
  ExpectRefused(LoadBytes("counts2.off", "OFF\n-3 1 0\n"), "counts2.off", "counts");
  ExpectRefused(LoadBytes("nocounts.off", "OFF\n"), "nocounts.off", "ends before");
}

TEST(OffReaderTest, RefusesHeaderCountsTheFileCannotHold) {
  // 5000 vertices declared, 2 present: refused from the size, before any parsing (21
  // bytes: room for one face of 8 bytes and two vertices of 6 at least).
  ExpectRefused(LoadBytes("trunc.off", "OFF\n5000 1 0\n0 0 0\n1 0 0\n3 0 1 2\n"),
                "trunc.off",
                "header declares 5000 vertices but the file can hold at most 2");
  // 2^31: a count no int holds.
  ExpectRefused(
      LoadBytes("huge.off", "OFF\n2147483648 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "huge.off", "header declares 2147483648 vertices but the file can hold at most");
  ExpectRefused(LoadBytes("faces.off", "OFF\n3 100000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                "faces.off",
                "header declares 100000 faces but the file can hold at most");
}

TEST(OffReaderTest, RefusesTruncationTheSizeCheckCannotSee) {
  // Long comments make the file big enough for the declared counts.
  const std::string padding = "# " + std::string(200, 'x') + "\n";
  ExpectRefused(LoadBytes("short_v.off", "OFF\n5 1 0\n" + padding + "0 0 0\n1 0 0\n"),
                "short_v.off", "truncated: the file ends after 2 of 5 vertices");
  ExpectRefused(LoadBytes("short_f.off",
                          "OFF\n3 4 0\n" + padding + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                "short_f.off", "truncated: the file ends after 1 of 4 faces");
  ExpectRefused(
      LoadBytes("short_line.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n" + padding),
      "short_line.off", "line 4: vertex 1 has fewer than 3 coordinates");
}

TEST(OffReaderTest, RefusesAHugeFaceSizeWithoutAllocatingIt) {
  ExpectRefused(LoadBytes("valence.off",
                          "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                          "4000000000 0 1 2\n"),
                "valence.off",
                "line 7: face 0 declares 4000000000 vertices but its line holds 3");
}

TEST(OffReaderTest, RefusesNonFiniteAndUnparsableCoordinates) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e400"}) {
    const std::string text =
        std::string("OFF\n3 1 0\n0 0 0\n1 ") + bad + " 0\n0 1 0\n3 0 1 2\n";
    const std::string part = std::string(bad) == "1e400"
                                 ? "'1e400' is not a number"
                                 : "line 4: vertex 1 has a non-finite coordinate";
    ExpectRefused(LoadBytes("nonfinite.off", text), "nonfinite.off", part);
  }
  ExpectRefused(LoadBytes("word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"),
                "word.off", "line 4: vertex 1: 'x' is not a number");
}

TEST(OffReaderTest, RefusesBadFaceIndices) {
  // The comment keeps the size check (8 bytes per face at least) out of the way.
  const std::string vertices = "OFF\n3 1 0\n# padding\n0 0 0\n1 0 0\n0 1 0\n";
  ExpectRefused(LoadBytes("range.off", vertices + "3 0 1 3\n"), "range.off",
                "face 0 references vertex 3 but the file has 3 vertices");
  ExpectRefused(LoadBytes("negative.off", vertices + "3 0 -1 2\n"), "negative.off",
                "line 7: face 0 has a negative vertex id -1");
  ExpectRefused(LoadBytes("big.off", vertices + "3 0 1 99999999999\n"), "big.off",
                "references vertex 99999999999");
  ExpectRefused(LoadBytes("frac.off", vertices + "3 0 1.5 2\n"), "frac.off",
                "'1.5' is not a vertex id");
  ExpectRefused(LoadBytes("two.off", vertices + "2 0 1\n"), "two.off",
                "face 0 has 2 vertices (a face needs at least 3)");
  ExpectRefused(LoadBytes("count.off", vertices + "x 0 1 2\n"), "count.off",
                "'x' is not a vertex count");
}

TEST(OffReaderTest, RefusesNoFacesAndZeroArea) {
  ExpectRefused(LoadBytes("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"),
                "nofaces.off", "no faces");
  ExpectRefused(LoadBytes("flat.off", "OFF\n3 1 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n"),
                "flat.off", "all 1 faces are degenerate");
}

TEST(OffReaderTest, RefusesUnsupportedVariantsAndTrailingData) {
  ExpectRefused(LoadBytes("binary.off", "OFF BINARY\n"), "binary.off",
                "binary OFF is not supported");
  ExpectRefused(
      LoadBytes("four.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n"),
      "four.off", "'4OFF' (non-3D vertices) is not supported");
  ExpectRefused(
      LoadBytes("trailing.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"),
      "trailing.off", "line 7: unexpected data after the 1 faces");
}

}  // namespace
}  // namespace cmaps
