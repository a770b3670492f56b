// Tests of the geodesic icosphere: counts, closed oriented sphere, mirror symmetry.
#include "collection/internal/icosphere.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <set>

namespace cmaps::collection_internal {
namespace {

TEST(IcosphereTest, CountsAndUnitVertices) {
  for (const int f : {1, 2, 5, 16}) {
    const Icosphere sphere(f);
    EXPECT_EQ(sphere.vertices().rows(), 10 * f * f + 2) << f;
    EXPECT_EQ(sphere.faces().rows(), 20 * f * f) << f;
    EXPECT_LT((sphere.vertices().rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-12);
  }
}

TEST(IcosphereTest, ClosedOutwardManifoldCoveringTheSphere) {
  const Icosphere sphere(6);
  const auto& v = sphere.vertices();
  const auto& f = sphere.faces();
  std::map<std::pair<int, int>, int> directed;
  double solid_angle = 0.0;
  for (int t = 0; t < f.rows(); ++t) {
    for (int c = 0; c < 3; ++c) ++directed[{f(t, c), f(t, (c + 1) % 3)}];
    const Eigen::Vector3d a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    ASSERT_GT(a.dot(b.cross(c)), 0.0);  // counter-clockwise seen from outside
    // Van Oosterom-Strackee solid angle of the spherical triangle.
    solid_angle +=
        2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
  }
  EXPECT_NEAR(solid_angle, 4.0 * M_PI, 1e-9);  // covers the sphere once
}

TEST(IcosphereTest, VertexSetIsMirrorSymmetric) {
  const Icosphere sphere(7);
  std::set<std::tuple<long, long, long>> keys;
  auto key = [](const Eigen::Vector3d& p) {
    return std::tuple<long, long, long>(
        std::lround(p.x() * 1e9), std::lround(p.y() * 1e9), std::lround(p.z() * 1e9));
  };
  for (int i = 0; i < sphere.vertices().rows(); ++i) {
    keys.insert(key(sphere.vertices().row(i)));
  }
  for (int i = 0; i < sphere.vertices().rows(); ++i) {
    Eigen::Vector3d p = sphere.vertices().row(i);
    p.x() = -p.x();
    EXPECT_TRUE(keys.count(key(p))) << i;
  }
}

TEST(AdjacencyTest, NeighboursOfATetrahedron) {
  Eigen::MatrixX3i faces(4, 3);
  faces << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  const Adjacency adjacency = BuildAdjacency(4, faces);
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(adjacency.offsets[v + 1] - adjacency.offsets[v], 3);
  }
  EXPECT_EQ(adjacency.ids[0], 1);
  EXPECT_EQ(adjacency.ids[2], 3);
}

}  // namespace
}  // namespace cmaps::collection_internal
