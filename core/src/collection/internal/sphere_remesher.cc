// Isotropic remeshing in the parameter domain (split, collapse, flip, relax).
#include "collection/internal/sphere_remesher.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <span>
#include <vector>

namespace cmaps::collection_internal {
namespace {

using Face = std::array<int, 3>;

// A spherical triangle is positively oriented (seen from outside) and not a sliver:
// 3 det(a, b, c) against its longest edge squared (a flat right isosceles triangle
// scores about 0.5 times its own scale). Parameter triangles may legitimately be
// thin where the surface map stretches one way, hence the low bar.
bool Positive(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
              const Eigen::Vector3d& c) {
  const double triple = (b - a).cross(c - a).dot(a + b + c);
  const double longest =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return triple > 1e-4 * longest;
}

Eigen::Vector3d Normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
  return (b - a).cross(c - a);
}

// Area over longest edge squared: 0.433 for an equilateral triangle, about half the
// smallest angle (in radians) for a sliver.
double Quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const Eigen::Vector3d& c) {
  const double longest =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0 ? 0.5 * Normal(a, b, c).norm() / longest : 0.0;
}

// The angle at `apex` of the triangle (apex, u, v).
double Angle(const Eigen::Vector3d& apex, const Eigen::Vector3d& u,
             const Eigen::Vector3d& v) {
  const Eigen::Vector3d p = u - apex, q = v - apex;
  return std::atan2(p.cross(q).norm(), p.dot(q));
}

// An operation may not leave a triangle worse than this unless it was already.
constexpr double kMinQuality = 0.08;  // smallest angle about 9 degrees

int Third(const Face& f, int a, int b) {
  for (const int v : f) {
    if (v != a && v != b) return v;
  }
  return -1;
}

// Lists per vertex in compressed rows, rebuilt per pass without per-vertex allocations.
struct Csr {
  std::vector<int> offsets, ids;
  std::span<const int> operator[](int v) const {
    return {ids.data() + offsets[v], static_cast<size_t>(offsets[v + 1] - offsets[v])};
  }
  // From (key, value) pairs with keys in [0, n); values in pair order per key.
  void Build(int n, const std::vector<std::pair<int, int>>& pairs) {
    offsets.assign(n + 1, 0);
    for (const auto& [key, value] : pairs) ++offsets[key + 1];
    for (int v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    ids.resize(pairs.size());
    std::vector<int> next(offsets.begin(), offsets.end() - 1);
    for (const auto& [key, value] : pairs) ids[next[key]++] = value;
  }
};

struct Edge {
  int a, b;     // a < b
  int face_ab;  // the face holding a -> b
  int face_ba;  // the face holding b -> a
};

class Remesher {
 public:
  Remesher(const SphereMesh& start, const SurfaceMap& surface, double target)
      : surface_(surface), high_(4.0 / 3.0 * target), low_(4.0 / 5.0 * target) {
    for (int v = 0; v < start.params.rows(); ++v) {
      p_.push_back(start.params.row(v).transpose().normalized());
      x_.push_back(surface_(p_.back()));
    }
    for (int f = 0; f < start.faces.rows(); ++f) {
      faces_.push_back({start.faces(f, 0), start.faces(f, 1), start.faces(f, 2)});
    }
  }

  int SplitLong();
  int CollapseShort();
  int FlipEdges();
  void RelaxTangentially();
  SphereMesh Result() const;

 private:
  void BuildTopology();
  double Length(int a, int b) const { return (x_[a] - x_[b]).norm(); }
  // Whether faces `before` may become `after` (corner by corner; parameter points and
  // surface points given): every new face positive in the parameter domain, its
  // surface normal not turned over, and the worst surface quality not falling below
  // min(kMinQuality, the worst before).
  struct Corners {
    std::array<Eigen::Vector3d, 3> p, x;
  };
  static bool Acceptable(const std::vector<Corners>& before,
                         const std::vector<Corners>& after);
  Corners CornersOf(const Face& f) const {
    return {{p_[f[0]], p_[f[1]], p_[f[2]]}, {x_[f[0]], x_[f[1]], x_[f[2]]}};
  }
  // Sorted neighbours; faces around each vertex; undirected edges in face order.
  Csr neighbors_;
  Csr vertex_faces_;
  std::vector<Corners> before_, after_;  // scratch of Acceptable() callers
  std::vector<Edge> edges_;

  const SurfaceMap& surface_;
  double high_, low_;
  std::vector<Eigen::Vector3d> p_, x_;
  std::vector<Face> faces_;
};

bool Remesher::Acceptable(const std::vector<Corners>& before,
                          const std::vector<Corners>& after) {
  double worst_before = kMinQuality;
  for (const Corners& c : before)
    worst_before = std::min(worst_before, Quality(c.x[0], c.x[1], c.x[2]));
  for (size_t k = 0; k < after.size(); ++k) {
    const Corners& c = after[k];
    if (!Positive(c.p[0], c.p[1], c.p[2])) return false;
    if (Quality(c.x[0], c.x[1], c.x[2]) < worst_before) return false;
    if (k < before.size()) {
      const Corners& old = before[k];
      if (Normal(c.x[0], c.x[1], c.x[2]).dot(Normal(old.x[0], old.x[1], old.x[2])) <=
          0.0) {
        return false;
      }
    }
  }
  return true;
}

void Remesher::BuildTopology() {
  const int n = static_cast<int>(p_.size());
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(3 * faces_.size());
  for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
    for (const int v : faces_[f]) pairs.emplace_back(v, f);
  }
  vertex_faces_.Build(n, pairs);
  // The face across directed edge a -> b holds b -> a, and is a face of b.
  auto holds = [this](int f, int from, int to) {
    const Face& face = faces_[f];
    for (int c = 0; c < 3; ++c) {
      if (face[c] == from && face[(c + 1) % 3] == to) return true;
    }
    return false;
  };
  edges_.clear();
  pairs.clear();
  for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = faces_[f][c], b = faces_[f][(c + 1) % 3];
      if (a > b) continue;
      for (const int g : vertex_faces_[b]) {
        if (g != f && holds(g, b, a)) {
          edges_.push_back({a, b, f, g});
          pairs.emplace_back(a, b);
          pairs.emplace_back(b, a);
          break;
        }
      }
    }
  }
  neighbors_.Build(n, pairs);
  for (int v = 0; v < n; ++v) {
    std::sort(neighbors_.ids.begin() + neighbors_.offsets[v],
              neighbors_.ids.begin() + neighbors_.offsets[v + 1]);
  }
}

int Remesher::SplitLong() {
  BuildTopology();
  std::vector<std::pair<double, int>> candidates;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const double length = Length(edges_[e].a, edges_[e].b);
    if (length > high_) candidates.emplace_back(-length, e);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> locked(faces_.size(), false);
  int count = 0;
  for (const auto& [negative_length, e] : candidates) {
    const Edge& edge = edges_[e];
    if (locked[edge.face_ab] || locked[edge.face_ba]) continue;
    const int a = edge.a, b = edge.b;
    const int c = Third(faces_[edge.face_ab], a, b);
    const int d = Third(faces_[edge.face_ba], a, b);
    // The parameter midpoint may land off the chord where the surface bends sharply
    // (it then adds the detail the chord cut off, e.g. a thin limb's tip); it must not
    // crowd c or d, which would seed slivers. (Passes are capped, so splitting always
    // stops.)
    const Eigen::Vector3d pm = (p_[a] + p_[b]).normalized();
    const Eigen::Vector3d xm = surface_(pm);
    if (std::min((xm - x_[c]).norm(), (xm - x_[d]).norm()) < 0.25 * low_) continue;
    const int m = static_cast<int>(p_.size());
    p_.push_back(pm);
    x_.push_back(xm);
    faces_[edge.face_ab] = {a, m, c};
    faces_.push_back({m, b, c});
    faces_[edge.face_ba] = {b, m, d};
    faces_.push_back({m, a, d});
    locked[edge.face_ab] = locked[edge.face_ba] = true;
    ++count;
  }
  return count;
}

int Remesher::CollapseShort() {
  BuildTopology();
  std::vector<std::pair<double, int>> candidates;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const double length = Length(edges_[e].a, edges_[e].b);
    if (length < low_) candidates.emplace_back(length, e);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> locked(p_.size(), false), dead(faces_.size(), false);
  int count = 0;
  std::vector<int> common;
  for (const auto& [length, e] : candidates) {
    const Edge& edge = edges_[e];
    const int a = edge.a, b = edge.b;
    if (locked[a] || locked[b]) continue;
    const int c = Third(faces_[edge.face_ab], a, b);
    const int d = Third(faces_[edge.face_ba], a, b);
    // Link condition: a and b share exactly the two opposite vertices.
    common.clear();
    std::set_intersection(neighbors_[a].begin(), neighbors_[a].end(),
                          neighbors_[b].begin(), neighbors_[b].end(),
                          std::back_inserter(common));
    if (common.size() != 2) continue;
    if (neighbors_[c].size() <= 3 || neighbors_[d].size() <= 3) continue;
    if (neighbors_[a].size() + neighbors_[b].size() - 4 < 3) continue;
    const Eigen::Vector3d pm = (p_[a] + p_[b]).normalized();
    const Eigen::Vector3d xm = surface_(pm);
    // No new edge longer than the split threshold, unless the edge it replaces was
    // already longer (a sliver next to a long edge must be able to go).
    bool ok = true;
    for (const int v : {a, b}) {
      for (const int w : neighbors_[v]) {
        if (w == a || w == b) continue;
        const double old = std::max(
            Length(v, w),
            std::binary_search(neighbors_[w].begin(), neighbors_[w].end(), v == a ? b : a)
                ? Length(v == a ? b : a, w)
                : 0.0);
        if ((xm - x_[w]).norm() > std::max(high_, old)) ok = false;
      }
    }
    // No fold, in the parameter domain or on the surface, and no sliver.
    std::vector<Corners>& before = before_;
    std::vector<Corners>& after = after_;
    before.clear();
    after.clear();
    for (const int v : {a, b}) {
      for (const int f : vertex_faces_[v]) {
        if (f == edge.face_ab || f == edge.face_ba) continue;
        Corners old = CornersOf(faces_[f]), moved = old;
        for (int k = 0; k < 3; ++k) {
          if (faces_[f][k] == a || faces_[f][k] == b) {
            moved.p[k] = pm;
            moved.x[k] = xm;
          }
        }
        before.push_back(old);
        after.push_back(moved);
      }
    }
    before.push_back(CornersOf(faces_[edge.face_ab]));
    before.push_back(CornersOf(faces_[edge.face_ba]));
    ok = ok && Acceptable(before, after);
    if (!ok) continue;
    for (const int f : vertex_faces_[b]) {
      for (int& u : faces_[f]) {
        if (u == b) u = a;
      }
    }
    p_[a] = pm;
    x_[a] = xm;
    dead[edge.face_ab] = dead[edge.face_ba] = true;
    for (const int v : {a, b}) {
      locked[v] = true;
      for (const int w : neighbors_[v]) locked[w] = true;
    }
    ++count;
  }
  std::vector<Face> alive;
  alive.reserve(faces_.size());
  for (size_t f = 0; f < faces_.size(); ++f) {
    if (!dead[f]) alive.push_back(faces_[f]);
  }
  faces_.swap(alive);
  return count;
}

int Remesher::FlipEdges() {
  BuildTopology();
  std::vector<int> degree(p_.size());
  for (size_t v = 0; v < p_.size(); ++v)
    degree[v] = static_cast<int>(neighbors_[v].size());
  std::vector<bool> locked(p_.size(), false);
  int count = 0;
  auto deviation = [](int d) { return (d - 6) * (d - 6); };
  for (const Edge& edge : edges_) {
    const int a = edge.a, b = edge.b;
    const int c = Third(faces_[edge.face_ab], a, b);
    const int d = Third(faces_[edge.face_ba], a, b);
    if (locked[a] || locked[b] || locked[c] || locked[d] || c == d) continue;
    if (std::binary_search(neighbors_[c].begin(), neighbors_[c].end(), d)) continue;
    if (degree[a] <= 3 || degree[b] <= 3) continue;
    // Flip a non-Delaunay edge (opposite angles on the surface summing over pi: the
    // obtuse slivers a split leaves next to a nearly collinear vertex), or one whose
    // flip brings the four valences closer to 6 without making the new edge
    // non-Delaunay.
    const double opposite = Angle(x_[c], x_[a], x_[b]) + Angle(x_[d], x_[a], x_[b]);
    const double flipped = Angle(x_[a], x_[c], x_[d]) + Angle(x_[b], x_[c], x_[d]);
    const int before = deviation(degree[a]) + deviation(degree[b]) +
                       deviation(degree[c]) + deviation(degree[d]);
    const int after = deviation(degree[a] - 1) + deviation(degree[b] - 1) +
                      deviation(degree[c] + 1) + deviation(degree[d] + 1);
    const bool delaunay_flip = opposite > std::numbers::pi + 1e-9;
    const bool valence_flip = after < before && flipped <= std::numbers::pi;
    if (!delaunay_flip && !valence_flip) continue;
    // New faces (a, d, c) and (d, b, c): positive, no sliver, not creased.
    const Face new_ab = {a, d, c}, new_ba = {d, b, c};
    if (!Acceptable({CornersOf(faces_[edge.face_ab]), CornersOf(faces_[edge.face_ba])},
                    {CornersOf(new_ab), CornersOf(new_ba)})) {
      continue;
    }
    const Eigen::Vector3d n1 = Normal(x_[a], x_[d], x_[c]),
                          n2 = Normal(x_[d], x_[b], x_[c]);
    if (n1.dot(n2) <= 0.5 * n1.norm() * n2.norm()) continue;
    faces_[edge.face_ab] = {a, d, c};
    faces_[edge.face_ba] = {d, b, c};
    --degree[a];
    --degree[b];
    ++degree[c];
    ++degree[d];
    locked[a] = locked[b] = locked[c] = locked[d] = true;
    ++count;
  }
  return count;
}

void Remesher::RelaxTangentially() {
  BuildTopology();
  constexpr double kStep = 0.5;
  constexpr double kH = 1e-5;
  for (int v = 0; v < static_cast<int>(p_.size()); ++v) {
    if (neighbors_[v].empty()) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double nearest = 1e300;
    for (const int w : neighbors_[v]) {
      centroid += x_[w];
      nearest = std::min(nearest, (p_[w] - p_[v]).norm());
    }
    centroid /= static_cast<double>(neighbors_[v].size());
    // Least-squares tangent step: G(p + s1 t1 + s2 t2) ~ x + J s = centroid.
    const Eigen::Vector3d& p = p_[v];
    const Eigen::Vector3d t1 = p.unitOrthogonal();
    const Eigen::Vector3d t2 = p.cross(t1);
    Eigen::Matrix<double, 3, 2> jacobian;
    jacobian.col(0) = (surface_((p + kH * t1).normalized()) - x_[v]) / kH;
    jacobian.col(1) = (surface_((p + kH * t2).normalized()) - x_[v]) / kH;
    const Eigen::Matrix2d normal = jacobian.transpose() * jacobian;
    if (std::abs(normal.determinant()) < 1e-18) continue;
    Eigen::Vector2d s = normal.inverse() * (jacobian.transpose() * (centroid - x_[v]));
    s *= kStep;
    const double cap = 0.5 * nearest;
    if (s.norm() > cap) s *= cap / s.norm();
    const Eigen::Vector3d moved = (p + s.x() * t1 + s.y() * t2).normalized();
    const Eigen::Vector3d moved_x = surface_(moved);
    std::vector<Corners>& before = before_;
    std::vector<Corners>& after = after_;
    before.clear();
    after.clear();
    for (const int f : vertex_faces_[v]) {
      Corners old = CornersOf(faces_[f]), next = old;
      for (int k = 0; k < 3; ++k) {
        if (faces_[f][k] == v) {
          next.p[k] = moved;
          next.x[k] = moved_x;
        }
      }
      before.push_back(old);
      after.push_back(next);
    }
    if (!Acceptable(before, after)) continue;
    p_[v] = moved;
    x_[v] = moved_x;
  }
}

SphereMesh Remesher::Result() const {
  // Drop vertices no face uses (those collapsed away), keeping the order of the rest.
  std::vector<bool> used(p_.size(), false);
  for (const Face& f : faces_) {
    for (const int v : f) used[v] = true;
  }
  std::vector<int> new_id(p_.size(), -1);
  int n = 0;
  for (size_t v = 0; v < p_.size(); ++v) {
    if (used[v]) new_id[v] = n++;
  }
  SphereMesh mesh;
  mesh.params.resize(n, 3);
  for (size_t v = 0; v < p_.size(); ++v) {
    if (used[v]) mesh.params.row(new_id[v]) = p_[v].transpose();
  }
  mesh.faces.resize(static_cast<Eigen::Index>(faces_.size()), 3);
  for (size_t f = 0; f < faces_.size(); ++f) {
    mesh.faces.row(f) << new_id[faces_[f][0]], new_id[faces_[f][1]], new_id[faces_[f][2]];
  }
  return mesh;
}

}  // namespace

SphereMesh RemeshIsotropic(const SphereMesh& start, const SurfaceMap& surface,
                           const RemeshOptions& options) {
  Remesher remesher(start, surface, options.target_edge);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    // Each pass changes an independent set of edges; a few per round suffice since
    // rounds repeat.
    for (int pass = 0; pass < 4 && remesher.SplitLong() > 0; ++pass) {
    }
    for (int pass = 0; pass < 2 && remesher.CollapseShort() > 0; ++pass) {
    }
    for (int pass = 0; pass < 2 && remesher.FlipEdges() > 0; ++pass) {
    }
    remesher.RelaxTangentially();
  }
  for (int sweep = 0; sweep < 2; ++sweep) remesher.RelaxTangentially();
  return remesher.Result();
}

}  // namespace cmaps::collection_internal
