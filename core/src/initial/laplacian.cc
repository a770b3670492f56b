// Cotangent Laplacian and lumped mass on the main component (see laplacian.h).
#include "cmaps/initial/laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// Orients the faces of each edge-connected patch consistently (breadth-first over
// manifold edges), then each patch so that its signed volume about `center` is
// positive. Returns the number of faces flipped by the propagation.
int64_t OrientFaces(const Eigen::MatrixX3d& vertices, Eigen::MatrixX3i& faces,
                    LaplacianSummary& summary) {
  const int num_faces = static_cast<int>(faces.rows());
  absl::flat_hash_map<uint64_t, std::vector<int>> edge_faces;
  edge_faces.reserve(static_cast<size_t>(num_faces) * 2);
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
  };
  for (int f = 0; f < num_faces; ++f) {
    for (int k = 0; k < 3; ++k)
      edge_faces[key(faces(f, k), faces(f, (k + 1) % 3))].push_back(f);
  }
  for (const auto& [edge, list] : edge_faces) {
    if (list.size() > 2) ++summary.num_non_manifold_edges;
  }
  // Whether face f contains the directed edge a -> b.
  auto has_directed = [&](int f, int a, int b) {
    for (int k = 0; k < 3; ++k) {
      if (faces(f, k) == a && faces(f, (k + 1) % 3) == b) return true;
    }
    return false;
  };
  const Eigen::RowVector3d center = vertices.colwise().mean();
  std::vector<uint8_t> visited(num_faces, 0);
  int64_t reoriented = 0;
  std::vector<int> patch;
  for (int seed = 0; seed < num_faces; ++seed) {
    if (visited[seed]) continue;
    patch.clear();
    std::queue<int> queue;
    queue.push(seed);
    visited[seed] = 1;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      patch.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int a = faces(f, k), b = faces(f, (k + 1) % 3);
        const auto& list = edge_faces[key(a, b)];
        if (list.size() != 2) continue;  // boundary or non-manifold: stop here
        const int g = list[0] == f ? list[1] : list[0];
        if (visited[g]) continue;
        visited[g] = 1;
        // Consistent neighbours traverse the shared edge in opposite directions.
        if (has_directed(g, a, b)) {
          std::swap(faces(g, 1), faces(g, 2));
          ++reoriented;
        }
        queue.push(g);
      }
    }
    double volume = 0.0;
    for (int f : patch) {
      const Eigen::RowVector3d p = vertices.row(faces(f, 0)) - center;
      const Eigen::RowVector3d q = vertices.row(faces(f, 1)) - center;
      const Eigen::RowVector3d r = vertices.row(faces(f, 2)) - center;
      volume += p.dot(q.cross(r));
    }
    if (volume < 0.0) {
      for (int f : patch) std::swap(faces(f, 1), faces(f, 2));
      if (patch.size() * 2 > static_cast<size_t>(num_faces))
        summary.globally_flipped = true;
    }
  }
  return reoriented;
}

}  // namespace

absl::Status LaplacianOptions::Validate() const {
  if (!(degenerate_relative_area >= 0.0 && degenerate_relative_area < 0.1)) {
    return absl::InvalidArgumentError("degenerate_relative_area must be in [0, 0.1)");
  }
  if (!(cot_clamp >= 1.0 && std::isfinite(cot_clamp))) {
    return absl::InvalidArgumentError("cot_clamp must be finite and >= 1");
  }
  if (!(min_relative_mass > 0.0 && min_relative_mass < 1.0)) {
    return absl::InvalidArgumentError("min_relative_mass must be in (0, 1)");
  }
  return absl::OkStatus();
}

std::string LaplacianSummary::BriefReport() const {
  return absl::StrFormat(
      "laplacian: %d of %d vertices (%d components), %d faces, %d degenerate, %d "
      "clamped cot, %d mass floored, %d faces reoriented%s",
      num_component_vertices, num_vertices, num_components, num_component_faces,
      num_degenerate_faces, num_clamped_cotangents, num_mass_floored,
      num_faces_reoriented, globally_flipped ? ", turned outward" : "");
}

absl::StatusOr<CotanLaplacian> BuildCotanLaplacian(const TriangleMesh& mesh,
                                                   const LaplacianOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int num_vertices = mesh.num_vertices();
  const int num_faces = mesh.num_faces();
  if (!mesh.vertices.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(mesh.name, ": non-finite coordinate"));
  }
  CotanLaplacian out;
  out.summary.num_vertices = num_vertices;

  // Geometry of every face; degenerate ones are dropped before anything else.
  std::vector<uint8_t> usable(num_faces, 0);
  std::vector<double> face_area(num_faces, 0.0);
  for (int f = 0; f < num_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      if (v < 0 || v >= num_vertices) {
        return absl::InvalidArgumentError(
            absl::StrCat(mesh.name, ": face ", f, " has vertex id ", v, " out of range"));
      }
    }
    const int a = mesh.faces(f, 0), b = mesh.faces(f, 1), c = mesh.faces(f, 2);
    if (a == b || b == c || c == a) {
      ++out.summary.num_degenerate_faces;
      continue;
    }
    const Eigen::Vector3d pa = mesh.vertices.row(a), pb = mesh.vertices.row(b),
                          pc = mesh.vertices.row(c);
    const double area = 0.5 * (pb - pa).cross(pc - pa).norm();
    const double longest = std::max(
        {(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    if (!(area > options.degenerate_relative_area * longest) || !(area > 0.0)) {
      ++out.summary.num_degenerate_faces;
      continue;
    }
    usable[f] = 1;
    face_area[f] = area;
  }

  // Components through shared vertices of usable faces; keep the one of largest area.
  std::vector<int> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<uint8_t> referenced(num_vertices, 0);
  for (int f = 0; f < num_faces; ++f) {
    if (!usable[f]) continue;
    const int a = Find(parent, mesh.faces(f, 0));
    referenced[mesh.faces(f, 0)] = referenced[mesh.faces(f, 1)] =
        referenced[mesh.faces(f, 2)] = 1;
    for (int k = 1; k < 3; ++k) {
      const int b = Find(parent, mesh.faces(f, k));
      if (a != b) parent[b] = a;
    }
  }
  absl::flat_hash_map<int, double> component_area;
  for (int f = 0; f < num_faces; ++f) {
    if (usable[f]) component_area[Find(parent, mesh.faces(f, 0))] += face_area[f];
  }
  out.summary.num_components = static_cast<int64_t>(component_area.size());
  int best = -1;
  double best_area = 0.0;
  for (const auto& [root, area] : component_area) {
    if (area > best_area || (area == best_area && root < best)) {
      best = root;
      best_area = area;
    }
  }
  if (best < 0 || !(best_area > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(mesh.name, ": no face of positive area"));
  }
  out.vertex_to_component.assign(num_vertices, -1);
  for (int v = 0; v < num_vertices; ++v) {
    if (referenced[v] && Find(parent, v) == best) {
      out.vertex_to_component[v] = static_cast<int>(out.component_vertices.size());
      out.component_vertices.push_back(v);
    }
  }
  const int nc = out.num_vertices();
  if (nc < 4) {
    return absl::InvalidArgumentError(
        absl::StrCat(mesh.name, ": main component has only ", nc, " vertices"));
  }
  out.area = best_area;
  const double scale = 1.0 / std::sqrt(best_area);
  out.vertices.resize(nc, 3);
  for (int c = 0; c < nc; ++c)
    out.vertices.row(c) = mesh.vertices.row(out.component_vertices[c]);
  const Eigen::RowVector3d centroid = out.vertices.colwise().mean();
  out.vertices = ((out.vertices.rowwise() - centroid) * scale).eval();

  std::vector<int> kept;
  for (int f = 0; f < num_faces; ++f) {
    if (usable[f] && Find(parent, mesh.faces(f, 0)) == best) kept.push_back(f);
  }
  out.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      out.faces(static_cast<Eigen::Index>(i), k) =
          out.vertex_to_component[mesh.faces(kept[i], k)];
    }
  }
  out.summary.num_component_vertices = nc;
  out.summary.num_component_faces = static_cast<int64_t>(kept.size());
  out.summary.num_faces_reoriented = OrientFaces(out.vertices, out.faces, out.summary);

  // Stiffness: for the angle at corner k of a face, w = cot / 2 on the opposite edge.
  // cot = (|e_i|^2 + |e_j|^2 - |e_k|^2) / (4 A): lengths only, hence intrinsic.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(kept.size() * 12);
  out.mass = Eigen::VectorXd::Zero(nc);
  for (Eigen::Index f = 0; f < out.faces.rows(); ++f) {
    const int idx[3] = {out.faces(f, 0), out.faces(f, 1), out.faces(f, 2)};
    const Eigen::Vector3d p[3] = {out.vertices.row(idx[0]), out.vertices.row(idx[1]),
                                  out.vertices.row(idx[2])};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int k = 0; k < 3; ++k) out.mass[idx[k]] += area / 3.0;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // edge (i, j) opposite corner k
      const Eigen::Vector3d u = p[i] - p[k], w = p[j] - p[k];
      double cot = u.dot(w) / (2.0 * area);
      if (std::abs(cot) > options.cot_clamp) {
        cot = std::copysign(options.cot_clamp, cot);
        ++out.summary.num_clamped_cotangents;
      }
      const double weight = 0.5 * cot;
      triplets.emplace_back(idx[i], idx[j], -weight);
      triplets.emplace_back(idx[j], idx[i], -weight);
      triplets.emplace_back(idx[i], idx[i], weight);
      triplets.emplace_back(idx[j], idx[j], weight);
    }
  }
  out.stiffness.resize(nc, nc);
  out.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  const double floor = options.min_relative_mass * out.mass.sum() / nc;
  for (int c = 0; c < nc; ++c) {
    if (out.mass[c] < floor) {
      out.mass[c] = floor;
      ++out.summary.num_mass_floored;
    }
  }
  return out;
}

}  // namespace cmaps
