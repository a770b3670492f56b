// The default collection's parametric figure: body, limb tubes and their blends.
#include "collection/internal/figure.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmaps::collection_internal {
namespace {

constexpr double kBlendEnd = 0.25;  // limb coordinate t where the body blend ends
constexpr double kRimBlend = 0.5;   // t where the tube has forgotten the rim's shape
constexpr int kMeridianSamples = 257;

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double WrapAngle(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

// Cylindrical coordinates of point `q` (relative to the limb origin) about the axis.
struct Cylindrical {
  double axial, radial, angle;
};
Cylindrical ToCylindrical(const Limb& limb, const Eigen::Vector3d& q) {
  const double a = q.dot(limb.direction);
  const Eigen::Vector3d lateral = q - a * limb.direction;
  return {a, lateral.norm(), std::atan2(lateral.dot(limb.f2), lateral.dot(limb.f1))};
}

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& c) {
  Eigen::Vector3d axis =
      std::abs(c.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  return axis.cross(c).normalized();
}

}  // namespace

Figure::Figure(BodyPlan plan) : plan_(plan) {
  using V = Eigen::Vector3d;
  if (plan == BodyPlan::kHumanoid) {
    // Upright (y), facing +z, arms in an A-pose. Torso 0.6 wide, 1.0 tall.
    axes_ = V(0.30, 0.50, 0.18);
    AddLimbPair(V(0, 1, 0), 0.50, V(0, 1, 0), 0.28, 0.13, true, LimbKind::kHead);  // head
    AddLimbPair(V(0.94, 0.34, 0), 0.42, V(1, -0.35, 0), 0.85, 0.065, false,
                LimbKind::kArmOrLeg);  // arms
    AddLimbPair(V(0.42, -0.91, 0), 0.42, V(0.1, -1, 0), 0.95, 0.09, false,
                LimbKind::kArmOrLeg);  // legs
    // Belly: 40 degrees of support around the front of the torso, more than 50
    // degrees from every limb disk, so the limbs' blends never see it.
    bump_center_ = V(0, 0.15, 1).normalized();
    bump_radius_ = 0.7;
    bump_height_ = 0.10;
  } else {
    // Four legs down (-y), head forward (+z), tail back. Body 1.2 long.
    axes_ = V(0.25, 0.25, 0.60);
    AddLimbPair(V(0, 0.35, 1), 0.50, V(0, 0.5, 1), 0.35, 0.14, true,
                LimbKind::kHead);  // head
    AddLimbPair(V(0, 0.30, -1), 0.30, V(0, 0.35, -1), 0.55, 0.05, true,
                LimbKind::kTail);  // tail
    AddLimbPair(V(0.5, -0.75, 0.55), 0.38, V(0.1, -1, 0.05), 0.70, 0.07, false,
                LimbKind::kArmOrLeg);
    AddLimbPair(V(0.5, -0.75, -0.55), 0.38, V(0.1, -1, -0.05), 0.70, 0.07, false,
                LimbKind::kArmOrLeg);
  }
}

void Figure::AddLimbPair(const Eigen::Vector3d& center, double disk_radius,
                         const Eigen::Vector3d& direction, double length,
                         double tip_radius, bool on_midline, LimbKind kind) {
  Limb limb;
  limb.center = center.normalized();
  limb.disk_radius = disk_radius;
  limb.direction = direction.normalized();
  limb.length = length;
  limb.tip_radius = tip_radius;
  limb.kind = kind;
  const int index = static_cast<int>(limbs_.size());
  if (on_midline) {
    // e1 in the symmetry plane x = 0, so that the azimuth flips sign under Mirror().
    limb.e1 = Eigen::Vector3d::UnitX().cross(limb.center).normalized();
    limb.mirror = index;
    FinishLimb(limb);
    limbs_.push_back(limb);
    return;
  }
  limb.e1 = AnyOrthogonal(limb.center);
  limb.mirror = index + 1;
  Limb other = limb;
  other.center = Mirror(limb.center);
  other.e1 = Mirror(limb.e1);
  other.direction = Mirror(limb.direction);
  other.mirror = index;
  FinishLimb(limb);
  FinishLimb(other);
  limbs_.push_back(limb);
  limbs_.push_back(other);
}

void Figure::FinishLimb(Limb& limb) {
  const Eigen::Vector3d& d = limb.direction;
  limb.e2 = limb.center.cross(limb.e1);
  limb.origin = axes_.cwiseProduct(limb.center);
  const Eigen::Vector3d be1 = axes_.cwiseProduct(limb.e1);
  limb.f1 = (be1 - be1.dot(d) * d).normalized();
  limb.f2 = d.cross(limb.f1);

  // The rim of the disk on the body: its mean axial offset and mean radius start the
  // meridian, so the blend moves the body little.
  const int num_rim = 64;
  double rim_axial = 0.0, rim_radius = 0.0;
  for (int k = 0; k < num_rim; ++k) {
    const double psi = 2.0 * std::numbers::pi * k / num_rim;
    const Eigen::Vector3d u =
        std::cos(limb.disk_radius) * limb.center +
        std::sin(limb.disk_radius) * (std::cos(psi) * limb.e1 + std::sin(psi) * limb.e2);
    const Eigen::Vector3d q = axes_.cwiseProduct(u) - limb.origin;
    const double a = q.dot(d);
    rim_axial += a / num_rim;
    rim_radius += (q - a * d).norm() / num_rim;
  }
  limb.rim_axial = rim_axial;
  limb.rim_radius = rim_radius;

  // Meridian polyline: taper from the rim radius to the tip radius over the first 40%
  // of the tube, then a quarter circle closing the tip.
  std::vector<Eigen::Vector2d> polyline;
  const double tube = limb.length - rim_axial;
  const int num_tube = 200, num_cap = 60;
  for (int k = 0; k <= num_tube; ++k) {
    const double a = rim_axial + tube * k / num_tube;
    const double r =
        limb.tip_radius + (rim_radius - limb.tip_radius) *
                              (1.0 - SmoothStep((a - rim_axial) / (0.4 * tube)));
    polyline.emplace_back(a, r);
  }
  for (int k = 1; k <= num_cap; ++k) {
    const double angle = 0.5 * std::numbers::pi * k / num_cap;
    polyline.emplace_back(limb.length + limb.tip_radius * std::sin(angle),
                          limb.tip_radius * std::cos(angle));
  }
  // Resample uniformly in arc length from the rim (t = 0) to the tip (t = 1).
  std::vector<double> arc(polyline.size(), 0.0);
  for (size_t k = 1; k < polyline.size(); ++k) {
    arc[k] = arc[k - 1] + (polyline[k] - polyline[k - 1]).norm();
  }
  limb.meridian.resize(kMeridianSamples);
  size_t segment = 0;
  for (int i = 0; i < kMeridianSamples; ++i) {
    const double target = arc.back() * i / (kMeridianSamples - 1);
    while (segment + 2 < polyline.size() && arc[segment + 1] < target) ++segment;
    const double span = arc[segment + 1] - arc[segment];
    const double w =
        span > 0 ? std::clamp((target - arc[segment]) / span, 0.0, 1.0) : 0.0;
    limb.meridian[i] = (1 - w) * polyline[segment] + w * polyline[segment + 1];
  }

  // Posing bends only beyond every point of the blend zone, so the body and the
  // blend stay put (continuity at the rim).
  limbs_.push_back(limb);  // temporarily, so Evaluate() sees this limb
  double max_axial = rim_axial;
  for (int i = 0; i <= 16; ++i) {
    const double t = kBlendEnd * i / 16;
    const double alpha = (1.0 - t) * limb.disk_radius;
    for (int k = 0; k < num_rim; ++k) {
      const double psi = 2.0 * std::numbers::pi * k / num_rim;
      const Eigen::Vector3d u =
          std::cos(alpha) * limb.center +
          std::sin(alpha) * (std::cos(psi) * limb.e1 + std::sin(psi) * limb.e2);
      const FigurePoint p = Evaluate(u);
      max_axial = std::max(max_axial, (p.position - limb.origin).dot(d));
    }
  }
  limbs_.pop_back();
  limb.bend_start = max_axial + 0.02;
}

Eigen::Vector3d Figure::BodyBump(const Eigen::Vector3d& u) const {
  if (!(bump_radius_ > 0.0)) return Eigen::Vector3d::Zero();
  const double alpha = std::acos(std::clamp(u.dot(bump_center_), -1.0, 1.0));
  // 1 at the centre, 0 with zero slope at the rim of the support.
  const double profile = 1.0 - SmoothStep(alpha / bump_radius_);
  return Eigen::Vector3d(0.0, 0.0, bump_height_ * profile);
}

FigurePoint Figure::Evaluate(const Eigen::Vector3d& u) const {
  FigurePoint point;
  point.position = axes_.cwiseProduct(u) + BodyBump(u);
  for (int l = 0; l < static_cast<int>(limbs_.size()); ++l) {
    const Limb& limb = limbs_[l];
    const double cos_alpha = u.dot(limb.center);
    if (cos_alpha <= std::cos(limb.disk_radius)) continue;
    const double alpha = std::acos(std::min(cos_alpha, 1.0));
    const double t = 1.0 - alpha / limb.disk_radius;
    const double psi = std::atan2(u.dot(limb.e2), u.dot(limb.e1));
    const double x = t * (kMeridianSamples - 1);
    const int k = std::min(static_cast<int>(x), kMeridianSamples - 2);
    const double w = x - k;
    const Eigen::Vector2d m = (1 - w) * limb.meridian[k] + w * limb.meridian[k + 1];
    // The tube starts on the rim point of the same azimuth and forgets the rim's
    // slant by t = kRimBlend; the body point blends into it by t = kBlendEnd.
    const Eigen::Vector3d rim_u =
        std::cos(limb.disk_radius) * limb.center +
        std::sin(limb.disk_radius) * (std::cos(psi) * limb.e1 + std::sin(psi) * limb.e2);
    const Cylindrical rim = ToCylindrical(limb, axes_.cwiseProduct(rim_u) - limb.origin);
    const double keep = 1.0 - SmoothStep(t / kRimBlend);
    const Cylindrical tube = {m.x() + keep * (rim.axial - limb.rim_axial),
                              m.y() + keep * (rim.radial - limb.rim_radius),
                              psi + keep * WrapAngle(rim.angle - psi)};
    const double beta = SmoothStep(t / kBlendEnd);
    Cylindrical blend = tube;
    if (beta < 1.0) {
      const Cylindrical body = ToCylindrical(limb, point.position - limb.origin);
      blend = {(1 - beta) * body.axial + beta * tube.axial,
               (1 - beta) * body.radial + beta * tube.radial,
               body.angle + beta * WrapAngle(tube.angle - body.angle)};
    }
    point.position = limb.origin + blend.axial * limb.direction +
                     blend.radial * (std::cos(blend.angle) * limb.f1 +
                                     std::sin(blend.angle) * limb.f2);
    point.limb = l;
    point.limb_weight = beta;
    break;  // disks are disjoint
  }
  return point;
}

}  // namespace cmaps::collection_internal
