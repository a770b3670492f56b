// The rest shape of the default collection: a parametric surface over the unit
// sphere (the "parameter domain"). An ellipsoidal body B u carries limbs (head, arms,
// legs, tail); limb l owns the disk of parameter points within angle omega_l of its
// centre c_l and maps it onto a tapered tube with a round tip, blended into the body
// near the disk's rim. Blends are done in the limb's cylindrical coordinates (axial,
// radial, angle about its axis), and the tube starts exactly on the rim, so a limb
// leaving the body at a slant does not fold the surface. The figure is left-right
// symmetric: Position(P u) = P Position(u) with P = diag(-1, 1, 1), the parameter-space
// reflection that defines the mirrored ground truth. The humanoid also carries a belly
// (a smooth bump on the front of the torso, on the midline and away from every limb
// disk): without it the rest shape is symmetric in z as well, hence under the half
// turn about the vertical axis, an orientation-preserving isometry that no intrinsic or
// orientation-aware matcher can tell from the identity (the demo's maps then came out
// left-right "flipped" at random, 50% of them).
#ifndef CMAPS_COLLECTION_INTERNAL_FIGURE_H_
#define CMAPS_COLLECTION_INTERNAL_FIGURE_H_

#include <Eigen/Core>
#include <vector>

namespace cmaps::collection_internal {

enum class BodyPlan { kHumanoid, kQuadruped };
enum class LimbKind { kArmOrLeg, kHead, kTail };

struct Limb {
  // Parameter domain.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // c: unit vector
  double disk_radius = 0.0;                          // omega: angle of the disk
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero();      // orthonormal azimuth frame at c,
  Eigen::Vector3d e2 = Eigen::Vector3d::Zero();      //   e2 = c x e1
  // Space: the limb is a surface of revolution about the axis origin + a * direction.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // on the body surface, B c
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // unit
  Eigen::Vector3d f1 = Eigen::Vector3d::Zero();          // unit, orthogonal to direction,
  Eigen::Vector3d f2 = Eigen::Vector3d::Zero();          //   f2 = direction x f1
  double length = 0.0;      // axial length of the tube (from origin to the tip cap)
  double tip_radius = 0.0;  // radius of the tube's end and its round cap
  // The meridian (axial, radial), uniform in arc length from the rim (t = 0) to the
  // tip (t = 1); it starts at the rim's mean axial offset and mean radius. (The
  // remesher, not this parameterization, makes the sampling even.)
  std::vector<Eigen::Vector2d> meridian;
  double rim_axial = 0.0, rim_radius = 0.0;
  double bend_start = 0.0;  // axial coordinate past which posing may bend the limb:
                            // beyond every point of the body blend
  int mirror = -1;          // index of the mirror limb (itself on the midline)
  LimbKind kind = LimbKind::kArmOrLeg;
};

struct FigurePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // rest position
  int limb = -1;             // limb whose disk holds the parameter point, or -1
  double limb_weight = 0.0;  // 0 on the body, rising to 1 across the blend zone
};

class Figure {
 public:
  explicit Figure(BodyPlan plan);

  FigurePoint Evaluate(const Eigen::Vector3d& u) const;  // u: unit vector
  Eigen::Vector3d Position(const Eigen::Vector3d& u) const {
    return Evaluate(u).position;
  }

  const std::vector<Limb>& limbs() const { return limbs_; }
  const Eigen::Vector3d& body_axes() const { return axes_; }  // diagonal of B
  BodyPlan plan() const { return plan_; }

 private:
  void AddLimbPair(const Eigen::Vector3d& center, double disk_radius,
                   const Eigen::Vector3d& direction, double length, double tip_radius,
                   bool on_midline, LimbKind kind);
  void FinishLimb(Limb& limb);

  // Displacement of the body surface at parameter point u (the humanoid's belly).
  Eigen::Vector3d BodyBump(const Eigen::Vector3d& u) const;

  BodyPlan plan_;
  Eigen::Vector3d axes_;
  Eigen::Vector3d bump_center_ = Eigen::Vector3d::UnitZ();  // unit, on the midline
  double bump_radius_ = 0.0;  // angle of its support (0: no bump)
  double bump_height_ = 0.0;  // along +z at the centre
  std::vector<Limb> limbs_;
};

// The parameter-space (and rest-space) reflection x -> -x.
inline Eigen::Vector3d Mirror(const Eigen::Vector3d& v) { return {-v.x(), v.y(), v.z()}; }

}  // namespace cmaps::collection_internal

#endif  // CMAPS_COLLECTION_INTERNAL_FIGURE_H_
