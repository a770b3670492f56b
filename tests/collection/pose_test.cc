// Tests of posing: the axis bend against its analytic form, isometry of cross
// sections, and mirror-symmetric poses.
#include "collection/internal/pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace cmaps::collection_internal {
namespace {

TEST(AxisBendTest, OneJointIsACircularArc) {
  // Axis along y from the origin; one joint turning by theta about z over [1, 2]:
  // the axis follows an arc of radius 1 / theta, then a straight line.
  const double theta = 0.8;
  const Joint joint{Eigen::Vector3d::UnitZ(), theta, 1.0, 2.0};
  const Joint no_twist{Eigen::Vector3d::UnitX(), 0.0, 0.0, 1.0};
  const AxisBend bend(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), {joint},
                      no_twist, 3.0);
  // Before the joint: untouched.
  const Eigen::Vector3d before(0.3, 0.7, -0.2);
  EXPECT_LT((bend.Apply(before, bend.Axial(before)) - before).norm(), 1e-15);
  // At the end of the joint: the arc's end point. Rotating y about z by theta turns it
  // towards -x: centre of curvature at (-r, 1, 0).
  const double r = 1.0 / theta;
  const Eigen::Vector3d end_expected(-r + r * std::cos(theta), 1.0 + r * std::sin(theta),
                                     0.0);
  const Eigen::Vector3d on_axis(0.0, 2.0, 0.0);
  EXPECT_LT((bend.Apply(on_axis, 2.0) - end_expected).norm(), 1e-6);
  // Beyond: straight on along the turned direction; lateral offsets turn rigidly.
  const Eigen::Vector3d far(0.1, 2.5, 0.05);
  const Eigen::Vector3d direction(-std::sin(theta), std::cos(theta), 0.0);
  const Eigen::Vector3d lateral = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                  Eigen::Vector3d(0.1, 0.0, 0.05);
  EXPECT_LT((bend.Apply(far, 2.5) - (end_expected + 0.5 * direction + lateral)).norm(),
            1e-6);
}

TEST(AxisBendTest, CrossSectionsMoveRigidly) {
  const Joint a{Eigen::Vector3d::UnitX(), 0.6, 0.2, 0.6};
  const Joint b{Eigen::Vector3d(0, 0, 1), -0.9, 0.7, 1.0};
  const Joint twist{Eigen::Vector3d::UnitY(), 0.4, 0.0, 1.0};
  const AxisBend bend(Eigen::Vector3d(0.1, -0.2, 0.0), Eigen::Vector3d::UnitY(), {a, b},
                      twist, 2.0);
  for (const double axial : {0.1, 0.4, 0.8, 1.5}) {
    const Eigen::Vector3d p(0.1 + 0.05, -0.2 + axial, 0.03);
    const Eigen::Vector3d q(0.1 - 0.02, -0.2 + axial, -0.06);
    const double before = (p - q).norm();
    const double after = (bend.Apply(p, axial) - bend.Apply(q, axial)).norm();
    EXPECT_NEAR(after, before, 1e-12) << axial;
  }
  // The axis keeps its length (arc length of the bent axis curve).
  double length = 0.0;
  Eigen::Vector3d previous = bend.Apply(Eigen::Vector3d(0.1, -0.2, 0.0), 0.0);
  for (int i = 1; i <= 2000; ++i) {
    const double axial = 2.0 * i / 2000;
    const Eigen::Vector3d point =
        bend.Apply(Eigen::Vector3d(0.1, -0.2 + axial, 0.0), axial);
    length += (point - previous).norm();
    previous = point;
  }
  EXPECT_NEAR(length, 2.0, 1e-3);
}

TEST(PosedFigureTest, SymmetricPosesAreMirrorSymmetric) {
  const Figure figure(BodyPlan::kHumanoid);
  PoseOptions options;
  options.symmetric = true;
  options.similarity = false;
  Random random(11);
  const PosedFigure posed(figure, options, random);
  Random points(12);
  double moved = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d u = points.UnitVector();
    ASSERT_LT((Mirror(posed.Position(u)) - posed.Position(Mirror(u))).norm(), 1e-9);
    moved = std::max(moved, (posed.Position(u) - figure.Position(u)).norm());
  }
  EXPECT_GT(moved, 0.1);  // it is a real pose, not the rest shape
}

TEST(PosedFigureTest, RestWithoutAmplitudeAndSimilarityIsAMotion) {
  const Figure figure(BodyPlan::kQuadruped);
  PoseOptions options;
  options.amplitude = 0.0;
  Random random(5);
  const PosedFigure posed(figure, options, random);
  // A similarity: all distance ratios equal.
  Random points(6);
  std::vector<Eigen::Vector3d> u;
  for (int i = 0; i < 50; ++i) u.push_back(points.UnitVector());
  const double ratio = (posed.Position(u[0]) - posed.Position(u[1])).norm() /
                       (figure.Position(u[0]) - figure.Position(u[1])).norm();
  EXPECT_GT(ratio, 0.8 - 1e-9);
  EXPECT_LT(ratio, 1.25 + 1e-9);
  for (int i = 2; i < 50; ++i) {
    const double r = (posed.Position(u[i]) - posed.Position(u[i - 1])).norm() /
                     (figure.Position(u[i]) - figure.Position(u[i - 1])).norm();
    EXPECT_NEAR(r, ratio, 1e-9);
  }
}

}  // namespace
}  // namespace cmaps::collection_internal
