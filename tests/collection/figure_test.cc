// Tests of the parametric figure: mirror symmetry, continuity across the limb rims,
// no folded triangles, disjoint limb disks.
#include "collection/internal/figure.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "collection/internal/icosphere.h"
#include "collection/internal/random.h"

namespace cmaps::collection_internal {
namespace {

class FigureTest : public ::testing::TestWithParam<BodyPlan> {};

TEST_P(FigureTest, IsMirrorSymmetric) {
  const Figure figure(GetParam());
  Random random(3);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d u = random.UnitVector();
    const Eigen::Vector3d a = Mirror(figure.Position(u));
    const Eigen::Vector3d b = figure.Position(Mirror(u));
    ASSERT_LT((a - b).norm(), 1e-12) << u.transpose();
  }
}

TEST_P(FigureTest, LimbDisksAreDisjointAndMirrored) {
  const Figure figure(GetParam());
  const auto& limbs = figure.limbs();
  for (size_t i = 0; i < limbs.size(); ++i) {
    EXPECT_EQ(limbs[limbs[i].mirror].mirror, static_cast<int>(i));
    EXPECT_LT((Mirror(limbs[i].center) - limbs[limbs[i].mirror].center).norm(), 1e-15);
    for (size_t j = i + 1; j < limbs.size(); ++j) {
      const double angle = std::acos(limbs[i].center.dot(limbs[j].center));
      EXPECT_GT(angle, limbs[i].disk_radius + limbs[j].disk_radius) << i << " " << j;
    }
  }
}

TEST_P(FigureTest, ContinuousAcrossRimsAndSmoothElsewhere) {
  // Small parameter steps make small surface steps: the largest stretch seen is a
  // bounded multiple of the body's, wherever the step is (rims included).
  const Figure figure(GetParam());
  Random random(4);
  double worst = 0.0;
  for (const Limb& limb : figure.limbs()) {
    for (int i = 0; i < 2000; ++i) {
      const double psi = random.Uniform(0, 2 * M_PI);
      const double alpha = limb.disk_radius * random.Uniform(0.97, 1.03);
      const Eigen::Vector3d u =
          std::cos(alpha) * limb.center +
          std::sin(alpha) * (std::cos(psi) * limb.e1 + std::sin(psi) * limb.e2);
      const Eigen::Vector3d w = (u + 1e-6 * random.UnitVector()).normalized();
      worst = std::max(worst,
                       (figure.Position(u) - figure.Position(w)).norm() / (u - w).norm());
    }
  }
  EXPECT_LT(worst, 10.0);
}

TEST_P(FigureTest, NoFoldedTriangles) {
  // On a fine icosphere every image triangle agrees with the vertex normals around
  // it: the surface does not fold over itself.
  const Figure figure(GetParam());
  const Icosphere sphere(60);
  const auto& f = sphere.faces();
  std::vector<Eigen::Vector3d> x(sphere.vertices().rows());
  for (size_t v = 0; v < x.size(); ++v) x[v] = figure.Position(sphere.vertices().row(v));
  std::vector<Eigen::Vector3d> normal(f.rows()),
      vertex_normal(x.size(), Eigen::Vector3d::Zero());
  double volume = 0.0;
  for (int t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d &a = x[f(t, 0)], &b = x[f(t, 1)], &c = x[f(t, 2)];
    normal[t] = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) vertex_normal[f(t, k)] += normal[t];
    volume += a.dot(b.cross(c)) / 6.0;
  }
  int folded = 0;
  for (int t = 0; t < f.rows(); ++t) {
    for (int k = 0; k < 3; ++k) folded += normal[t].dot(vertex_normal[f(t, k)]) < 0.0;
  }
  EXPECT_EQ(folded, 0);
  EXPECT_GT(volume, 0.1);  // outward, and a solid body
}

INSTANTIATE_TEST_SUITE_P(BodyPlans, FigureTest,
                         ::testing::Values(BodyPlan::kHumanoid, BodyPlan::kQuadruped));

}  // namespace
}  // namespace cmaps::collection_internal
