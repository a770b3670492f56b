// Skinning-like posing of the figure: axis bends, random joint angles, similarity.
#include "collection/internal/pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmaps::collection_internal {
namespace {

constexpr int kCurveSteps = 1024;

// A unit vector orthogonal to `d`, at azimuth `phi` in the frame (f1, f2).
Eigen::Vector3d Orthogonal(const Eigen::Vector3d& f1, const Eigen::Vector3d& f2,
                           double phi) {
  return std::cos(phi) * f1 + std::sin(phi) * f2;
}

// The joint of a mirror limb that makes the pair's pose mirror-symmetric:
// P R_k(angle) P = R_{-P k}(angle).
Joint MirrorJoint(const Joint& joint) {
  Joint mirrored = joint;
  mirrored.axis = -Mirror(joint.axis);
  return mirrored;
}

}  // namespace

AxisBend::AxisBend(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   std::vector<Joint> joints, const Joint& twist, double max_axial)
    : origin_(origin),
      direction_(direction.normalized()),
      joints_(std::move(joints)),
      twist_(twist) {
  identity_ = twist_.angle == 0.0;
  table_start_ = twist_.angle != 0.0 ? twist_.start : max_axial;
  for (const Joint& joint : joints_) {
    if (joint.angle != 0.0) {
      identity_ = false;
      table_start_ = std::min(table_start_, joint.start);
    }
  }
  if (identity_) return;
  const double table_end = std::max(max_axial, table_start_ + 1e-6);
  table_step_ = (table_end - table_start_) / kCurveSteps;
  curve_.resize(kCurveSteps + 1);
  curve_[0] = origin_ + table_start_ * direction_;
  for (int k = 0; k < kCurveSteps; ++k) {
    const double middle = table_start_ + (k + 0.5) * table_step_;
    curve_[k + 1] = curve_[k] + table_step_ * (Frame(middle) * direction_);
  }
}

Eigen::Matrix3d AxisBend::Frame(double a) const {
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  auto progress = [a](const Joint& joint) {
    return std::clamp((a - joint.start) / (joint.end - joint.start), 0.0, 1.0);
  };
  for (const Joint& joint : joints_) {
    if (joint.angle == 0.0) continue;
    frame = frame * Eigen::AngleAxisd(joint.angle * progress(joint), joint.axis).matrix();
  }
  if (twist_.angle != 0.0) {
    frame =
        frame * Eigen::AngleAxisd(twist_.angle * progress(twist_), direction_).matrix();
  }
  return frame;
}

Eigen::Vector3d AxisBend::Apply(const Eigen::Vector3d& x, double a) const {
  if (identity_ || a <= table_start_) return x;
  const double position = (a - table_start_) / table_step_;
  Eigen::Vector3d center;
  if (position >= kCurveSteps) {
    const double end = table_start_ + kCurveSteps * table_step_;
    center = curve_.back() + (a - end) * (Frame(end) * direction_);
  } else {
    const int k = static_cast<int>(position);
    const double w = position - k;
    center = (1.0 - w) * curve_[k] + w * curve_[k + 1];
  }
  const Eigen::Vector3d lateral = x - origin_ - a * direction_;
  return center + Frame(a) * lateral;
}

PosedFigure::PosedFigure(const Figure& figure, const PoseOptions& options, Random& random)
    : figure_(figure) {
  const double amp = options.amplitude;
  const std::vector<Limb>& limbs = figure.limbs();
  std::vector<std::vector<Joint>> joints(limbs.size());
  for (size_t l = 0; l < limbs.size(); ++l) {
    const Limb& limb = limbs[l];
    const double start = limb.bend_start;
    const double span = std::max(limb.length - start, 0.05);
    Joint root{Eigen::Vector3d::UnitX(), 0.0, start, start + 0.4 * span};
    Joint middle{Eigen::Vector3d::UnitX(), 0.0, start + 0.5 * span, start + 0.85 * span};
    // Ranges in radians: a head nods, a tail curls, arms and legs bend at two joints.
    const double root_range = limb.kind == LimbKind::kHead   ? 0.35
                              : limb.kind == LimbKind::kTail ? 0.8
                                                             : 0.8;
    const double middle_range = limb.kind == LimbKind::kHead   ? 0.0
                                : limb.kind == LimbKind::kTail ? 0.8
                                                               : 1.2;
    const bool midline = limb.mirror == static_cast<int>(l);
    if (options.symmetric && !midline && limb.mirror < static_cast<int>(l)) {
      for (const Joint& joint : joints[limb.mirror])
        joints[l].push_back(MirrorJoint(joint));
      continue;
    }
    if (options.symmetric && midline) {
      // Only bends within the symmetry plane (about the x axis) are self-symmetric.
      root.axis = middle.axis = Eigen::Vector3d::UnitX();
    } else {
      root.axis = Orthogonal(limb.f1, limb.f2, random.Uniform(0, 2 * std::numbers::pi));
      middle.axis = Orthogonal(limb.f1, limb.f2, random.Uniform(0, 2 * std::numbers::pi));
    }
    root.angle = amp * random.Uniform(-root_range, root_range);
    middle.angle = amp * random.Uniform(-middle_range, middle_range);
    joints[l] = {root, middle};
  }
  const Joint no_twist{Eigen::Vector3d::UnitX(), 0.0, 0.0, 1.0};
  for (size_t l = 0; l < limbs.size(); ++l) {
    limb_bends_.emplace_back(limbs[l].origin, limbs[l].direction, joints[l], no_twist,
                             limbs[l].length + 2.0 * limbs[l].tip_radius);
  }

  // The body: a bend forwards / backwards (always symmetric), a side bend and a twist.
  const bool humanoid = figure.plan() == BodyPlan::kHumanoid;
  const Eigen::Vector3d spine =
      humanoid ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d side =
      humanoid ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d origin =
      humanoid ? Eigen::Vector3d(0, -0.30, 0) : Eigen::Vector3d(0, 0, -0.45);
  const double zone = humanoid ? 0.6 : 0.9;
  Joint forward{Eigen::Vector3d::UnitX(), amp * random.Uniform(-0.35, 0.35), 0.0, zone};
  Joint sideways{side, amp * random.Uniform(-0.3, 0.3), 0.0, zone};
  Joint twist{spine, amp * random.Uniform(-0.4, 0.4), 0.0, zone};
  if (options.symmetric) sideways.angle = twist.angle = 0.0;
  body_bend_ = AxisBend(origin, spine, {forward, sideways}, twist, 4.0);
  for (const Limb& limb : limbs)
    limb_root_axial_.push_back(body_bend_.Axial(limb.origin));

  if (options.similarity) {
    rotation_ = random.Rotation();
    translation_ = Eigen::Vector3d(random.Uniform(-1, 1), random.Uniform(-1, 1),
                                   random.Uniform(-1, 1));
    scale_ = std::exp(random.Uniform(std::log(0.8), std::log(1.25)));
  }
}

Eigen::Vector3d PosedFigure::Position(const Eigen::Vector3d& u) const {
  const FigurePoint point = figure_.Evaluate(u);
  Eigen::Vector3d x = point.position;
  double body_axial = body_bend_.Axial(point.position);
  if (point.limb >= 0) {
    const AxisBend& bend = limb_bends_[point.limb];
    x = bend.Apply(x, bend.Axial(point.position));
    // A limb moves with the body where it is attached (skinning weight = blend).
    body_axial = (1.0 - point.limb_weight) * body_axial +
                 point.limb_weight * limb_root_axial_[point.limb];
  }
  x = body_bend_.Apply(x, body_axial);
  return scale_ * (rotation_ * x) + translation_;
}

}  // namespace cmaps::collection_internal
