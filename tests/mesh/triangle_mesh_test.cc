// FaceArea and SurfaceArea against analytic areas.
#include "cmaps/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/mesh_files.h"

namespace cmaps {
namespace {

TEST(TriangleMeshTest, UnitCubeHasAreaSix) {
  const TriangleMesh cube = test::ToMesh(test::UnitCubeTriangles());
  EXPECT_EQ(cube.num_vertices(), 8);
  EXPECT_EQ(cube.num_faces(), 12);
  EXPECT_DOUBLE_EQ(SurfaceArea(cube), 6.0);
  for (int f = 0; f < cube.num_faces(); ++f) EXPECT_DOUBLE_EQ(FaceArea(cube, f), 0.5);
}

TEST(TriangleMeshTest, TetrahedronArea) {
  const TriangleMesh tet = test::ToMesh(test::Tetrahedron());
  // Three right triangles with legs 1 and an equilateral one with side sqrt(2).
  EXPECT_DOUBLE_EQ(SurfaceArea(tet), 1.5 + std::sqrt(3.0) / 2.0);
  EXPECT_DOUBLE_EQ(FaceArea(tet, 3), std::sqrt(3.0) / 2.0);
}

TEST(TriangleMeshTest, AreaScalesQuadratically) {
  TriangleMesh cube = test::ToMesh(test::UnitCubeTriangles());
  cube.vertices *= 3.0;
  EXPECT_DOUBLE_EQ(SurfaceArea(cube), 54.0);
}

}  // namespace
}  // namespace cmaps
