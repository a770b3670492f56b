// Posing the default collection's figure: smooth, nearly isometric bending of limbs
// and a mild bend and twist of the body, as skeletal skinning would give, then a
// similarity transform (rotation, translation, uniform scale).
#ifndef CMAPS_COLLECTION_INTERNAL_POSE_H_
#define CMAPS_COLLECTION_INTERNAL_POSE_H_

#include <Eigen/Core>
#include <vector>

#include "collection/internal/figure.h"
#include "collection/internal/random.h"

namespace cmaps::collection_internal {

// One joint of a bendable axis: the frame turns about `axis` (unit, orthogonal to
// the axis direction) by an angle growing linearly from 0 at axial coordinate `start`
// to `angle` at `end` (constant curvature angle / (end - start) in between).
struct Joint {
  Eigen::Vector3d axis;
  double angle = 0.0;
  double start = 0.0;
  double end = 1.0;
};

// Bends space along the axis origin + a * direction: a point with axial coordinate a
// and lateral offset q (orthogonal to the axis) goes to C(a) + R(a) q, where R(a) is
// the product of the joint rotations (then a twist about the direction) and C the
// curve with tangent R(a) * direction. The identity for a <= every joint's start.
// Lengths along the axis and, to first order, the lateral offsets are preserved, so
// the deformation is isometric up to curvature times lateral distance.
class AxisBend {
 public:
  AxisBend() = default;
  AxisBend(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
           std::vector<Joint> joints, const Joint& twist, double max_axial);

  double Axial(const Eigen::Vector3d& rest) const {
    return (rest - origin_).dot(direction_);
  }
  // `x` is the current position of a point whose axial coordinate (from its rest
  // position, or that of the point it moves with) is `a`.
  Eigen::Vector3d Apply(const Eigen::Vector3d& x, double a) const;

 private:
  Eigen::Matrix3d Frame(double a) const;

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitY();
  std::vector<Joint> joints_;
  Joint twist_;  // axis unused: the twist turns about direction_
  double table_start_ = 0.0, table_step_ = 1.0;
  std::vector<Eigen::Vector3d> curve_;  // C(a) at table_start_ + k * table_step_
  bool identity_ = true;
};

struct PoseOptions {
  double amplitude = 1.0;  // scales every angle
  bool symmetric = false;  // mirror limbs get mirrored joints; no twist, no side bend
  bool similarity = true;  // random rotation, translation in [-1, 1]^3, scale in
                           // [0.8, 1.25]
};

// A figure in one random pose.
class PosedFigure {
 public:
  PosedFigure(const Figure& figure, const PoseOptions& options, Random& random);

  // Position of parameter point u (unit vector) in this pose.
  Eigen::Vector3d Position(const Eigen::Vector3d& u) const;

 private:
  const Figure& figure_;
  std::vector<AxisBend> limb_bends_;
  AxisBend body_bend_;
  std::vector<double> limb_root_axial_;  // body axial coordinate of each limb's origin
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
  double scale_ = 1.0;
};

}  // namespace cmaps::collection_internal

#endif  // CMAPS_COLLECTION_INTERNAL_POSE_H_
