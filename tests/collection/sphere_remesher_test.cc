// Tests of the isotropic remesher on surfaces with known geometry.
#include "collection/internal/sphere_remesher.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>

#include "collection/internal/icosphere.h"

namespace cmaps::collection_internal {
namespace {

struct Stats {
  double median_edge = 0.0, min_edge = 0.0, max_edge = 0.0, area = 0.0;
  int euler = 0;
  bool closed = true;
  bool parameters_positive = true;
};

Stats Measure(const SphereMesh& mesh, const SurfaceMap& surface) {
  Stats stats;
  std::vector<Eigen::Vector3d> x(mesh.params.rows());
  for (size_t v = 0; v < x.size(); ++v) x[v] = surface(mesh.params.row(v).transpose());
  std::map<std::pair<int, int>, int> directed;
  std::vector<double> lengths;
  for (int f = 0; f < mesh.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(f, c), b = mesh.faces(f, (c + 1) % 3);
      ++directed[{a, b}];
      if (a < b) lengths.push_back((x[a] - x[b]).norm());
    }
    const Eigen::Vector3d p = mesh.params.row(mesh.faces(f, 0)),
                          q = mesh.params.row(mesh.faces(f, 1)),
                          r = mesh.params.row(mesh.faces(f, 2));
    if (p.dot(q.cross(r)) <= 0.0) stats.parameters_positive = false;
    stats.area += 0.5 * (x[mesh.faces(f, 1)] - x[mesh.faces(f, 0)])
                            .cross(x[mesh.faces(f, 2)] - x[mesh.faces(f, 0)])
                            .norm();
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1 || !directed.count({edge.second, edge.first})) stats.closed = false;
  }
  std::sort(lengths.begin(), lengths.end());
  stats.min_edge = lengths.front();
  stats.max_edge = lengths.back();
  stats.median_edge = lengths[lengths.size() / 2];
  stats.euler = static_cast<int>(mesh.params.rows() - lengths.size() + mesh.faces.rows());
  return stats;
}

TEST(SphereRemesherTest, ReachesTheTargetEdgeLengthOnAnEllipsoid) {
  // A strongly anisotropic ellipsoid: the icosphere's edges map to lengths differing
  // by 6x; the remesher evens them out around the target.
  const SurfaceMap ellipsoid = [](const Eigen::Vector3d& u) {
    return Eigen::Vector3d(0.5 * u.x(), 3.0 * u.y(), 0.5 * u.z());
  };
  const Icosphere start(8);
  RemeshOptions options;
  options.target_edge = 0.15;
  const SphereMesh mesh =
      RemeshIsotropic({start.vertices(), start.faces()}, ellipsoid, options);
  const Stats stats = Measure(mesh, ellipsoid);
  EXPECT_TRUE(stats.closed);
  EXPECT_TRUE(stats.parameters_positive);
  EXPECT_EQ(stats.euler, 2);
  EXPECT_NEAR(stats.median_edge, 0.15, 0.15 * 0.15);
  EXPECT_LT(stats.max_edge / stats.min_edge, 4.0);
  // Area of this prolate spheroid (a = 0.5, c = 3): 2 pi a^2 (1 + c / (a e) asin e),
  // e^2 = 1 - a^2 / c^2; the inscribed mesh is slightly smaller.
  const double a = 0.5, c = 3.0, e = std::sqrt(1.0 - a * a / (c * c));
  const double exact = 2.0 * M_PI * a * a * (1.0 + c / (a * e) * std::asin(e));
  EXPECT_LT(stats.area, exact);
  EXPECT_GT(stats.area, 0.97 * exact);
  // Vertex count near 2 A / (sqrt(3) L^2) for equilateral triangles.
  const double expected = 2.0 * exact / (std::sqrt(3.0) * 0.15 * 0.15);
  EXPECT_NEAR(mesh.params.rows(), expected, 0.15 * expected);
}

TEST(SphereRemesherTest, CoarsensAFineSphere) {
  const SurfaceMap sphere = [](const Eigen::Vector3d& u) { return u; };
  const Icosphere start(20);  // edges ~0.06
  RemeshOptions options;
  options.target_edge = 0.2;
  const SphereMesh mesh =
      RemeshIsotropic({start.vertices(), start.faces()}, sphere, options);
  const Stats stats = Measure(mesh, sphere);
  EXPECT_TRUE(stats.closed);
  EXPECT_TRUE(stats.parameters_positive);
  EXPECT_EQ(stats.euler, 2);
  EXPECT_NEAR(stats.median_edge, 0.2, 0.03);
  EXPECT_LT(stats.max_edge / stats.min_edge, 4.0);
}

}  // namespace
}  // namespace cmaps::collection_internal
