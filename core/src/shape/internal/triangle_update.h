// The local solvers of fast marching: the value at a triangle's third vertex T from
// the known values at the other two. Both work in the triangle's own plane with
// W = (0, 0) (value d0), O = (c, 0) (value d1) and T = (tx, ty), ty > 0. When the
// front cannot cross the edge W-O towards T, the value is that of the path through W
// or O, straight on in the plane (min(d0 + |WT|, d1 + |OT|)): for a mesh face these
// are edges, for a virtual triangle of an obtuse split (obtuse_split.h) they are the
// straight segments of the unfolding. Inputs are finite; no NaN can come out: every
// square root is guarded.
#ifndef CMAPS_SHAPE_INTERNAL_TRIANGLE_UPDATE_H_
#define CMAPS_SHAPE_INTERNAL_TRIANGLE_UPDATE_H_

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmaps::internal {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

inline double ThroughVertexUpdate(double d0, double d1, double c, double tx, double ty) {
  return std::min(d0 + std::sqrt(tx * tx + ty * ty),
                  d1 + std::sqrt((c - tx) * (c - tx) + ty * ty));
}

// Virtual point source: S is the point below the x axis at distance d0 from W and d1
// from O (intersection of two circles); the front is a circle around S, so the value
// at T is |S - T| when the segment S-T crosses W-O. On a flat mesh S is the true
// source. A ray passing next to W or O can miss both triangles on either side of it
// by rounding of d0, d1: the through-vertex path is then nearly straight, so it is
// the right answer rather than a fallback.
inline double PointSourceUpdate(double d0, double d1, double c, double tx, double ty) {
  // (d0^2 - d1^2) written as a product keeps precision when d0, d1 >> c.
  // Rounding tolerance: a source at W or O itself (d0 = 0 or d1 = 0, common next to
  // the source and on virtual triangles, whose edges are no mesh edges) lies exactly
  // on the boundary of both tests below.
  constexpr double kSlack = 1e-12;
  const double sx = ((d0 - d1) * (d0 + d1) + c * c) / (2.0 * c);
  double h2 = (d0 - sx) * (d0 + sx);
  if (!(h2 >= 0.0)) {
    if (!(h2 >= -kSlack * (d0 * d0 + d1 * d1 + c * c))) {  // |d0 - d1| > c: no S
      return ThroughVertexUpdate(d0, d1, c, tx, ty);
    }
    h2 = 0.0;
  }
  const double sy = -std::sqrt(h2);
  // S-T meets the x axis at x = (sx ty - tx sy) / (ty - sy), with ty - sy >= ty > 0:
  // test x in [0, c] without dividing.
  const double dy = ty - sy;
  const double x_dy = sx * ty - tx * sy;
  if (x_dy < -kSlack * c * dy || x_dy > (1.0 + kSlack) * c * dy) {
    return ThroughVertexUpdate(d0, d1, c, tx, ty);
  }
  const double dx = tx - sx;
  return std::sqrt(dx * dx + dy * dy);
}

// Kimmel & Sethian 1998, planar front: u linear on the triangle with |grad u| = 1.
// With a = W - T, b = O - T and Q = inverse Gram matrix of (a, b), u solves
// (U - u 1)^T Q (U - u 1) = 1, U = (d0, d1). Upwind: the characteristic arriving at T
// must come from inside the triangle (Q (u 1 - U) >= 0) and u >= max(d0, d1).
inline double PlanarFrontUpdate(double d0, double d1, double c, double tx, double ty) {
  const double ax = -tx, ay = -ty, bx = c - tx, by = -ty;
  const double aa = ax * ax + ay * ay;
  const double bb = bx * bx + by * by;
  const double ab = ax * bx + ay * by;
  const double det = c * ty * c * ty;  // aa * bb - ab^2 = (2 * area)^2
  const double qa = c * c;             // 1^T adj(G) 1
  const double qb = (bb - ab) * d0 + (aa - ab) * d1;
  const double qc = bb * d0 * d0 - 2.0 * ab * d0 * d1 + aa * d1 * d1 - det;
  const double disc = qb * qb - qa * qc;
  if (!(disc >= 0.0)) return ThroughVertexUpdate(d0, d1, c, tx, ty);
  const double u = (qb + std::sqrt(disc)) / qa;
  const double k0 = bb * (u - d0) - ab * (u - d1);
  const double k1 = aa * (u - d1) - ab * (u - d0);
  if (u < d0 || u < d1 || k0 < 0.0 || k1 < 0.0) {
    return ThroughVertexUpdate(d0, d1, c, tx, ty);
  }
  return u;
}

}  // namespace cmaps::internal

#endif  // CMAPS_SHAPE_INTERNAL_TRIANGLE_UPDATE_H_
