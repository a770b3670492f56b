#include "shape/internal/obtuse_split.h"

#include <algorithm>
#include <cmath>

namespace cmaps::internal {

uint64_t EdgeFaces::Key(int a, int b) {
  const auto lo = static_cast<uint32_t>(std::min(a, b));
  const auto hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

EdgeFaces::EdgeFaces(const Eigen::MatrixX3i& faces) {
  entries_.reserve(3 * static_cast<size_t>(faces.rows()));
  for (int f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    if (a == b || b == c || c == a) continue;
    entries_.emplace_back(Key(a, b), f);
    entries_.emplace_back(Key(b, c), f);
    entries_.emplace_back(Key(c, a), f);
  }
  std::sort(entries_.begin(), entries_.end());
}

int EdgeFaces::Across(int a, int b, int face) const {
  const uint64_t key = Key(a, b);
  const auto lo =
      std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(key, -1));
  if (lo == entries_.end() || lo->first != key) return -1;
  const auto next = lo + 1;
  if (next == entries_.end() || next->first != key) return -1;            // boundary edge
  if (next + 1 != entries_.end() && (next + 1)->first == key) return -1;  // non-manifold
  if (lo->second == face) return next->second;
  if (next->second == face) return lo->second;
  return -1;
}

namespace {

int ThirdVertex(const Eigen::MatrixX3i& faces, int f, int a, int b) {
  for (int k = 0; k < 3; ++k) {
    const int v = faces(f, k);
    if (v != a && v != b) return v;
  }
  return -1;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

std::optional<VirtualVertex> FindVirtualVertex(const Eigen::MatrixX3d& vertices,
                                               const Eigen::MatrixX3i& faces,
                                               const EdgeFaces& edge_faces, int face,
                                               int corner, int max_unfoldings) {
  const int t = faces(face, corner);
  const int p = faces(face, (corner + 1) % 3);
  const int q = faces(face, (corner + 2) % 3);
  const Eigen::Vector3d tp = vertices.row(p) - vertices.row(t);
  const Eigen::Vector3d tq = vertices.row(q) - vertices.row(t);
  const double lp = tp.norm();
  if (!(lp > 0.0)) return std::nullopt;
  const Eigen::Vector2d p2(lp, 0.0);
  const Eigen::Vector2d q2(tp.dot(tq) / lp, tp.cross(tq).norm() / lp);
  if (!(q2.y() > 0.0) || p2.dot(q2) >= 0.0) return std::nullopt;

  // Invariant: the section {v : v.p2 >= 0, v.q2 >= 0} enters the current face through
  // edge (e0, e1); e0 lies on P's side of the section, e1 on Q's side; `apex` is the
  // current face's third vertex in the plane.
  int e0 = p, e1 = q, current = face;
  Eigen::Vector2d e0_2 = p2, e1_2 = q2, apex_2 = Eigen::Vector2d::Zero();
  for (int step = 0; step < max_unfoldings; ++step) {
    const int g = edge_faces.Across(e0, e1, current);
    if (g < 0) return std::nullopt;
    const int w = ThirdVertex(faces, g, e0, e1);
    if (w < 0 || w == t || w == p || w == q) return std::nullopt;
    // Unfold face g into the plane, on the far side of (e0, e1) from the apex.
    const Eigen::Vector2d base = e1_2 - e0_2;
    const double length = base.norm();
    if (!(length > 0.0)) return std::nullopt;
    const double r0 = (vertices.row(w) - vertices.row(e0)).norm();
    const double r1 = (vertices.row(w) - vertices.row(e1)).norm();
    const double along = ((r0 - r1) * (r0 + r1) + length * length) / (2.0 * length);
    const double h2 = (r0 - along) * (r0 + along);
    if (!(h2 > 1e-24 * length * length)) return std::nullopt;  // degenerate face
    const Eigen::Vector2d u = base / length;
    const Eigen::Vector2d n(-u.y(), u.x());
    const double side = Cross(u, apex_2 - e0_2) > 0.0 ? -1.0 : 1.0;
    const Eigen::Vector2d w2 = e0_2 + along * u + side * std::sqrt(h2) * n;
    const double dp = w2.dot(p2);
    const double dq = w2.dot(q2);
    if (dp >= 0.0 && dq >= 0.0) return VirtualVertex{w, w2};
    if (dp < 0.0 && dq < 0.0) return std::nullopt;  // folded back behind T
    if (dp < 0.0) {  // w is on Q's side: the section leaves g through (e0, w)
      apex_2 = e1_2;
      e1 = w;
      e1_2 = w2;
    } else {  // w is on P's side: the section leaves g through (w, e1)
      apex_2 = e0_2;
      e0 = w;
      e0_2 = w2;
    }
    current = g;
  }
  return std::nullopt;
}

}  // namespace cmaps::internal
