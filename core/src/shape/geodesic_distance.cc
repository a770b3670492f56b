// Fast marching on triangle meshes (Kimmel & Sethian 1998); see geodesic_distance.h.
#include "cmaps/shape/geodesic_distance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "shape/internal/indexed_heap.h"
#include "shape/internal/obtuse_split.h"
#include "shape/internal/triangle_update.h"

namespace cmaps {
namespace {

using internal::kInfinity;

// A face (or virtual triangle) is skipped for triangle updates when its height is
// below this fraction of its size: its edges still carry the front.
constexpr double kDegenerateRatio = 1e-12;

// RelaxNearest keeps marching where the new distance exceeds the current nearest one
// by less than this fraction (see March).
constexpr double kRelaxSlack = 0.01;

struct OwnedStencil {
  int owner;
  int target;
  int other;
  double c;
  double tx;
  double ty;
};

// Triangle (t; x, y) given in a plane with t at the origin: one stencil per end of the
// edge (x, y), each in the frame of the vertex that triggers it. Returns false when the
// triangle is degenerate.
bool AddStencil(int t, int x, int y, const Eigen::Vector2d& x2, const Eigen::Vector2d& y2,
                std::vector<OwnedStencil>* out) {
  const Eigen::Vector2d e = y2 - x2;
  const double c = e.norm();
  if (!(c > 0.0)) return false;
  const Eigen::Vector2d u = e / c;
  const Eigen::Vector2d rel = -x2;  // t - x
  const double tx = rel.dot(u);
  const double ty = std::abs(rel.x() * u.y() - rel.y() * u.x());
  if (!(ty > kDegenerateRatio * (c + x2.norm()))) return false;
  out->push_back({x, t, y, c, tx, ty});
  out->push_back({y, t, x, c, c - tx, ty});
  return true;
}

bool IsDegenerate(const Eigen::MatrixX3d& vertices, int a, int b, int c) {
  if (a == b || b == c || c == a) return true;
  const Eigen::Vector3d ab = vertices.row(b) - vertices.row(a);
  const Eigen::Vector3d ac = vertices.row(c) - vertices.row(a);
  const Eigen::Vector3d bc = vertices.row(c) - vertices.row(b);
  const double longest2 =
      std::max({ab.squaredNorm(), ac.squaredNorm(), bc.squaredNorm()});
  return !(ab.cross(ac).norm() > kDegenerateRatio * longest2);
}

}  // namespace

absl::Status GeodesicOptions::Validate() const {
  if (update != TriangleUpdate::kPointSource && update != TriangleUpdate::kPlanarFront) {
    return absl::InvalidArgumentError("unknown triangle update");
  }
  if (max_unfoldings < 0 || max_unfoldings > 1000) {
    return absl::InvalidArgumentError(
        absl::StrFormat("max_unfoldings must be in [0, 1000], got %d", max_unfoldings));
  }
  return absl::OkStatus();
}

std::string GeodesicSummary::BriefReport() const {
  return absl::StrFormat(
      "fast marching: %d vertices, %d faces (%d degenerate), %d edges, %d obtuse angles "
      "(%d split), %d triangle updates",
      num_vertices, num_faces, num_degenerate_faces, num_edges, num_obtuse_angles,
      num_obtuse_split, num_triangle_updates);
}

absl::StatusOr<GeodesicDistance> GeodesicDistance::Create(
    const TriangleMesh& mesh, const GeodesicOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  if (!mesh.vertices.allFinite()) {
    return absl::InvalidArgumentError("mesh has a non-finite vertex coordinate");
  }
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      if (v < 0 || v >= nv) {
        return absl::InvalidArgumentError(
            absl::StrFormat("face %d refers to vertex %d, outside [0, %d)", f, v, nv));
      }
    }
  }

  GeodesicDistance g;
  g.num_vertices_ = nv;
  g.update_ = options.update;
  g.summary_.num_vertices = nv;
  g.summary_.num_faces = nf;

  // Edge graph (both directions, deduplicated): the updates along edges.
  std::vector<std::pair<int, int>> directed;
  directed.reserve(6 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      if (a == b) continue;
      directed.emplace_back(a, b);
      directed.emplace_back(b, a);
    }
  }
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  g.summary_.num_edges = static_cast<int64_t>(directed.size() / 2);
  g.edge_offsets_.assign(nv + 1, 0);
  g.edges_.reserve(directed.size());
  for (const auto& [a, b] : directed) {
    ++g.edge_offsets_[a + 1];
    g.edges_.push_back({b, (mesh.vertices.row(a) - mesh.vertices.row(b)).norm()});
  }
  for (int v = 0; v < nv; ++v) g.edge_offsets_[v + 1] += g.edge_offsets_[v];

  // Triangle updates: per face corner T, either the face itself or, for an obtuse
  // angle at T, the two virtual triangles through the splitting vertex.
  std::optional<internal::EdgeFaces> edge_faces;
  if (options.split_obtuse) edge_faces.emplace(mesh.faces);
  std::vector<OwnedStencil> owned;
  owned.reserve(6 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const int i0 = mesh.faces(f, 0), i1 = mesh.faces(f, 1), i2 = mesh.faces(f, 2);
    if (IsDegenerate(mesh.vertices, i0, i1, i2)) {
      ++g.summary_.num_degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int t = mesh.faces(f, k);
      const int p = mesh.faces(f, (k + 1) % 3);
      const int q = mesh.faces(f, (k + 2) % 3);
      const Eigen::Vector3d tp = mesh.vertices.row(p) - mesh.vertices.row(t);
      const Eigen::Vector3d tq = mesh.vertices.row(q) - mesh.vertices.row(t);
      const double lp = tp.norm();
      const Eigen::Vector2d p2(lp, 0.0);
      const Eigen::Vector2d q2(tp.dot(tq) / lp, tp.cross(tq).norm() / lp);
      if (tp.dot(tq) < 0.0) {
        ++g.summary_.num_obtuse_angles;
        if (edge_faces.has_value()) {
          const std::optional<internal::VirtualVertex> split =
              internal::FindVirtualVertex(mesh.vertices, mesh.faces, *edge_faces, f, k,
                                          options.max_unfoldings);
          if (split.has_value()) {
            const size_t before = owned.size();
            const bool left =
                AddStencil(t, p, split->vertex, p2, split->position, &owned);
            const bool right =
                AddStencil(t, split->vertex, q, split->position, q2, &owned);
            if (left && right) {
              ++g.summary_.num_obtuse_split;
              continue;
            }
            owned.resize(before);  // a degenerate half: keep the face itself
          }
        }
      }
      AddStencil(t, p, q, p2, q2, &owned);
    }
  }
  g.summary_.num_triangle_updates = static_cast<int64_t>(owned.size());
  // Counting sort by owner into CSR.
  g.stencil_offsets_.assign(nv + 1, 0);
  for (const OwnedStencil& s : owned) ++g.stencil_offsets_[s.owner + 1];
  for (int v = 0; v < nv; ++v) g.stencil_offsets_[v + 1] += g.stencil_offsets_[v];
  g.stencils_.resize(owned.size());
  std::vector<int> fill(g.stencil_offsets_.begin(), g.stencil_offsets_.end() - 1);
  for (const OwnedStencil& s : owned) {
    g.stencils_[fill[s.owner]++] = {s.target, s.other, s.c, s.tx, s.ty};
  }
  return g;
}

// Vertex states of a march.
constexpr uint8_t kUnknown = 0;
constexpr uint8_t kStopped = 1;  // RelaxNearest: known, but the front stops here
constexpr uint8_t kKnown = 2;

template <TriangleUpdate kUpdate, GeodesicDistance::MarchMode kMode>
int GeodesicDistance::March(std::span<const int> sources, double* dist, int label,
                            double* nearest_distance, int* nearest_label,
                            Workspace& ws) const {
  constexpr bool kRelax = kMode == MarchMode::kRelax;
  constexpr bool kMulti = kMode == MarchMode::kMultiSource;
  const int nv = num_vertices_;
  auto& heap = ws.heap;
  auto& state = ws.accepted;
  auto& touched = ws.touched;
  auto& owner = ws.owner;
  heap.clear();
  if constexpr (kRelax) {
    touched.clear();
  } else {
    ws.relax_ready = false;
    state.assign(nv, kUnknown);
    std::fill(dist, dist + nv, kInfinity);
  }
  if constexpr (kMulti) owner.assign(nv, -1);
  if (static_cast<int>(ws.heap_position.size()) != nv) ws.heap_position.assign(nv, -1);
  internal::IndexedHeap queue(heap, ws.heap_position);
  auto lower = [&](int v, double d, int from) {
    if constexpr (kRelax) {
      if (dist[v] == kInfinity) touched.push_back(v);
    }
    if constexpr (kMulti) owner[v] = from;
    dist[v] = d;
    queue.Push(v, d);
  };
  for (int s : sources) {
    if (s >= 0 && s < nv && dist[s] > 0.0) lower(s, 0.0, s);
  }

  int improved = 0;
  while (!queue.empty()) {
    const auto [d, v] = queue.Pop();
    // With several sources, a triangle update only combines two vertices reached from
    // the same source: the point-source model has one source (near the bisector of two
    // sources it would place a bogus one and under-estimate).
    [[maybe_unused]] const int from = kMulti ? owner[v] : 0;
    // RelaxNearest: a vertex that does not improve is known (others may use its value)
    // but only completes triangles with improved vertices; neither its edges nor its
    // other triangles can improve anything (triangle inequality).
    // The front goes on a little past the last improved vertex (kRelaxSlack) so that
    // the small triangle-inequality defect of the discrete distances does not cut off
    // vertices that the full field would improve.
    uint8_t required = kStopped;
    if constexpr (kRelax) {
      const double current = nearest_distance[v];
      if (!(d < current * (1.0 + kRelaxSlack))) {
        state[v] = kStopped;
        required = kKnown;
      } else {
        state[v] = kKnown;
        if (d < current) {
          nearest_distance[v] = d;
          nearest_label[v] = label;
          ++improved;
        }
      }
    } else {
      state[v] = kKnown;
    }
    if (required == kStopped) {
      for (int e = edge_offsets_[v]; e < edge_offsets_[v + 1]; ++e) {
        const Neighbor& n = edges_[e];
        if (state[n.vertex] != kUnknown) continue;
        const double nd = d + n.length;
        if (nd < dist[n.vertex]) lower(n.vertex, nd, from);
      }
    }
    for (int i = stencil_offsets_[v]; i < stencil_offsets_[v + 1]; ++i) {
      const Stencil& s = stencils_[i];
      if (state[s.target] != kUnknown || state[s.other] < required) continue;
      if constexpr (kMulti) {
        if (owner[s.other] != from) continue;
      }
      const double nd =
          kUpdate == TriangleUpdate::kPointSource
              ? internal::PointSourceUpdate(d, dist[s.other], s.c, s.tx, s.ty)
              : internal::PlanarFrontUpdate(d, dist[s.other], s.c, s.tx, s.ty);
      if (nd < dist[s.target]) lower(s.target, nd, from);
    }
  }
  if constexpr (kRelax) {
    for (int v : touched) {
      dist[v] = kInfinity;
      state[v] = kUnknown;
    }
  }
  return improved;
}

Eigen::VectorXd GeodesicDistance::DistancesFrom(std::span<const int> sources) const {
  Eigen::VectorXd distances;
  DistancesFrom(sources, &distances, nullptr);
  return distances;
}

void GeodesicDistance::DistancesFrom(std::span<const int> sources,
                                     Eigen::VectorXd* distances,
                                     Workspace* workspace) const {
  Workspace local;
  Workspace& ws = workspace != nullptr ? *workspace : local;
  if (distances->size() != num_vertices_) distances->resize(num_vertices_);
  double* d = distances->data();
  const bool multi = sources.size() > 1;
  if (update_ == TriangleUpdate::kPointSource) {
    if (multi) {
      March<TriangleUpdate::kPointSource, MarchMode::kMultiSource>(sources, d, 0, nullptr,
                                                                   nullptr, ws);
    } else {
      March<TriangleUpdate::kPointSource, MarchMode::kSingleSource>(sources, d, 0,
                                                                    nullptr, nullptr, ws);
    }
  } else {
    if (multi) {
      March<TriangleUpdate::kPlanarFront, MarchMode::kMultiSource>(sources, d, 0, nullptr,
                                                                   nullptr, ws);
    } else {
      March<TriangleUpdate::kPlanarFront, MarchMode::kSingleSource>(sources, d, 0,
                                                                    nullptr, nullptr, ws);
    }
  }
}

int GeodesicDistance::RelaxNearest(int source, int label,
                                   Eigen::VectorXd* nearest_distance,
                                   std::vector<int>* nearest_label,
                                   Workspace* workspace) const {
  if (source < 0 || source >= num_vertices_ ||
      nearest_distance->size() != num_vertices_ ||
      static_cast<int>(nearest_label->size()) != num_vertices_) {
    return 0;
  }
  Workspace local;
  Workspace& ws = workspace != nullptr ? *workspace : local;
  if (!ws.relax_ready || static_cast<int>(ws.tentative.size()) != num_vertices_) {
    ws.tentative.assign(num_vertices_, kInfinity);
    ws.accepted.assign(num_vertices_, kUnknown);
    ws.relax_ready = true;
  }
  const int sources[1] = {source};
  if (update_ == TriangleUpdate::kPointSource) {
    return March<TriangleUpdate::kPointSource, MarchMode::kRelax>(
        sources, ws.tentative.data(), label, nearest_distance->data(),
        nearest_label->data(), ws);
  }
  return March<TriangleUpdate::kPlanarFront, MarchMode::kRelax>(
      sources, ws.tentative.data(), label, nearest_distance->data(),
      nearest_label->data(), ws);
}

absl::StatusOr<Eigen::VectorXd> GeodesicDistancesFrom(const TriangleMesh& mesh,
                                                      std::span<const int> sources,
                                                      const GeodesicOptions& options) {
  absl::StatusOr<GeodesicDistance> geodesic = GeodesicDistance::Create(mesh, options);
  if (!geodesic.ok()) return geodesic.status();
  return geodesic->DistancesFrom(sources);
}

}  // namespace cmaps
