#include "cmaps/mesh/mesh_validation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "mesh/internal/validation.h"

namespace cmaps {
namespace {

// Disjoint sets with path halving and union by size.
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

bool FaceInRange(const TriangleMesh& mesh, int f) {
  for (int c = 0; c < 3; ++c) {
    const int v = mesh.faces(f, c);
    if (v < 0 || v >= mesh.num_vertices()) return false;
  }
  return true;
}

// Degenerate: a repeated index, or an area that is rounding noise (see
// kDegenerateRelativeArea). NaN areas count as degenerate too (callers reject NaN
// coordinates first).
bool IsDegenerate(const TriangleMesh& mesh, int f, double area) {
  const int a = mesh.faces(f, 0), b = mesh.faces(f, 1), c = mesh.faces(f, 2);
  if (a == b || b == c || a == c) return true;
  const Eigen::Vector3d pa = mesh.vertices.row(a), pb = mesh.vertices.row(b),
                        pc = mesh.vertices.row(c);
  const double longest = std::max(
      {(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
  return !(area > kDegenerateRelativeArea * longest);
}

// Edge counts over all faces: boundary (1 face), non-manifold (3+), and two-face
// edges whose faces run the same way along the edge.
void CountEdges(const TriangleMesh& mesh, MeshReport* report) {
  // One key per (face, edge): lo in bits 33-63, hi in bits 1-31, bit 0 set when the
  // face runs lo -> hi. Sorting plain integers groups each edge's faces.
  std::vector<uint64_t> keys;
  keys.reserve(3 * static_cast<size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(f, c), b = mesh.faces(f, (c + 1) % 3);
      const uint64_t lo = static_cast<uint64_t>(std::min(a, b));
      const uint64_t hi = static_cast<uint64_t>(std::max(a, b));
      keys.push_back(lo << 33 | hi << 1 | (a < b ? 1 : 0));
    }
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] >> 1 == keys[i] >> 1) ++j;
    const size_t n = j - i;
    if (n == 1) ++report->boundary_edges;
    if (n >= 3) ++report->non_manifold_edges;
    // Sorted, two faces run the same way iff their direction bits are equal.
    if (n == 2 && (keys[i] & 1) == (keys[i + 1] & 1))
      ++report->inconsistently_oriented_edges;
    i = j;
  }
}

// A vertex is non-manifold when its faces split into more than one fan: faces at v
// are connected when they share an edge (v, w), i.e. the link graph of v (one edge
// between the two other corners of each face) is disconnected.
int CountNonManifoldVertices(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  std::vector<int> start(nv + 1, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) ++start[mesh.faces(f, c) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> incident(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) incident[fill[mesh.faces(f, c)]++] = f;
  }
  int count = 0;
  std::vector<int> neighbours;
  std::vector<int> parent;
  for (int v = 0; v < nv; ++v) {
    if (start[v + 1] - start[v] < 2) continue;  // 0 or 1 face: one fan at most
    neighbours.clear();
    for (int k = start[v]; k < start[v + 1]; ++k) {
      for (int c = 0; c < 3; ++c) {
        const int w = mesh.faces(incident[k], c);
        if (w != v) neighbours.push_back(w);
      }
    }
    std::sort(neighbours.begin(), neighbours.end());
    neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
    parent.resize(neighbours.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto local = [&](int w) {
      return static_cast<int>(std::lower_bound(neighbours.begin(), neighbours.end(), w) -
                              neighbours.begin());
    };
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    int fans = static_cast<int>(neighbours.size());
    for (int k = start[v]; k < start[v + 1]; ++k) {
      int ends[2], n = 0;
      for (int c = 0; c < 3; ++c) {
        const int w = mesh.faces(incident[k], c);
        if (w != v) ends[n++] = local(w);
      }
      const int a = find(ends[0]), b = find(ends[1]);
      if (a != b) {
        parent[a] = b;
        --fans;
      }
    }
    if (fans > 1) ++count;
  }
  return count;
}

}  // namespace

std::vector<int> ConnectedComponents(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  UnionFind sets(nv);
  std::vector<char> referenced(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!FaceInRange(mesh, f)) continue;
    for (int c = 0; c < 3; ++c) referenced[mesh.faces(f, c)] = 1;
    sets.Union(mesh.faces(f, 0), mesh.faces(f, 1));
    sets.Union(mesh.faces(f, 0), mesh.faces(f, 2));
  }
  // Per root: area and smallest vertex (for a deterministic order on ties).
  std::vector<double> root_area(nv, 0.0);
  std::vector<int> root_min(nv, nv);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (FaceInRange(mesh, f)) root_area[sets.Find(mesh.faces(f, 0))] += FaceArea(mesh, f);
  }
  std::vector<int> roots;
  for (int v = 0; v < nv; ++v) {
    if (!referenced[v]) continue;
    const int r = sets.Find(v);
    if (root_min[r] == nv) roots.push_back(r);
    root_min[r] = std::min(root_min[r], v);
  }
  std::sort(roots.begin(), roots.end(), [&](int a, int b) {
    if (root_area[a] != root_area[b]) return root_area[a] > root_area[b];
    return root_min[a] < root_min[b];
  });
  std::vector<int> id_of_root(nv, -1);
  for (int k = 0; k < static_cast<int>(roots.size()); ++k) id_of_root[roots[k]] = k;
  std::vector<int> component(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (referenced[v]) component[v] = id_of_root[sets.Find(v)];
  }
  return component;
}

std::vector<double> ComponentAreas(const TriangleMesh& mesh,
                                   const std::vector<int>& component) {
  std::vector<double> areas;
  if (static_cast<int>(component.size()) != mesh.num_vertices()) return areas;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!FaceInRange(mesh, f)) continue;
    const int k = component[mesh.faces(f, 0)];
    if (k < 0) continue;
    if (k >= static_cast<int>(areas.size())) areas.resize(k + 1, 0.0);
    areas[k] += FaceArea(mesh, f);
  }
  return areas;
}

namespace mesh_internal {

absl::Status ValidateAndCleanInPlace(TriangleMesh* mesh, MeshReport* report) {
  const int nv = mesh->num_vertices();
  const int nf = mesh->num_faces();
  // Start from a clean report, keeping what the loader filled in.
  MeshReport fresh;
  fresh.format = std::move(report->format);
  fresh.input_faces = report->input_faces;
  fresh.polygons_triangulated = report->polygons_triangulated;
  fresh.stl_corners_merged = report->stl_corners_merged;
  *report = std::move(fresh);
  report->name = mesh->name;
  report->num_vertices = nv;
  if (nf == 0) return absl::InvalidArgumentError("no faces");
  if (nv == 0) return absl::InvalidArgumentError("no vertices");
  for (int v = 0; v < nv; ++v) {
    if (!mesh->vertices.row(v).allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "vertex ", v, " has a non-finite coordinate (", mesh->vertices(v, 0), " ",
          mesh->vertices(v, 1), " ", mesh->vertices(v, 2), ")"));
    }
  }
  for (int f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = mesh->faces(f, c);
      if (v < 0 || v >= nv) {
        return absl::InvalidArgumentError(absl::StrCat(
            "face ", f, " references vertex ", v, " but the mesh has ", nv, " vertices"));
      }
    }
  }

  // Degenerate faces, then duplicates among the rest (the first copy stays).
  std::vector<char> keep(nf, 1);
  int degenerate = 0;
  for (int f = 0; f < nf; ++f) {
    const double area = FaceArea(*mesh, f);
    if (!std::isfinite(area)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "face ", f, " has a non-finite area (coordinates too large for doubles)"));
    }
    if (IsDegenerate(*mesh, f, area)) {
      keep[f] = 0;
      ++degenerate;
    }
  }
  std::vector<std::pair<std::array<int, 3>, int>> keys;
  keys.reserve(nf - degenerate);
  for (int f = 0; f < nf; ++f) {
    if (!keep[f]) continue;
    std::array<int, 3> key = {mesh->faces(f, 0), mesh->faces(f, 1), mesh->faces(f, 2)};
    std::sort(key.begin(), key.end());
    keys.push_back({key, f});
  }
  std::sort(keys.begin(), keys.end());
  int duplicates = 0;
  for (size_t i = 1; i < keys.size(); ++i) {
    if (keys[i].first == keys[i - 1].first) {
      keep[keys[i].second] = 0;
      ++duplicates;
    }
  }
  const int kept = nf - degenerate - duplicates;
  report->degenerate_faces_removed = degenerate;
  report->duplicate_faces_removed = duplicates;
  if (kept == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("all ", nf, " faces are degenerate (zero area)"));
  }
  if (kept < nf) {
    Eigen::MatrixX3i faces(kept, 3);
    int row = 0;
    for (int f = 0; f < nf; ++f) {
      if (keep[f]) faces.row(row++) = mesh->faces.row(f);
    }
    mesh->faces = std::move(faces);
  }

  const double area = SurfaceArea(*mesh);
  if (!(area > 0.0) || !std::isfinite(area)) {
    return absl::InvalidArgumentError(absl::StrCat("surface area is ", area));
  }
  report->num_faces = kept;
  report->surface_area = area;

  CountEdges(*mesh, report);
  report->non_manifold_vertices = CountNonManifoldVertices(*mesh);
  const std::vector<int> component = ConnectedComponents(*mesh);
  report->unreferenced_vertices =
      static_cast<int>(std::count(component.begin(), component.end(), -1));
  const std::vector<double> areas = ComponentAreas(*mesh, component);
  report->num_components = static_cast<int>(areas.size());
  report->main_component_area_fraction = areas.empty() ? 0.0 : areas[0] / area;
  return absl::OkStatus();
}

}  // namespace mesh_internal

absl::StatusOr<TriangleMesh> ValidateAndClean(TriangleMesh mesh, MeshReport* report) {
  MeshReport local;
  MeshReport* out = report != nullptr ? report : &local;
  if (absl::Status s = mesh_internal::ValidateAndCleanInPlace(&mesh, out); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat(mesh.name, ": ", s.message()));
  }
  return mesh;
}

std::string MeshReport::BriefReport() const {
  return absl::StrFormat(
      "%s: %d vertices, %d faces, %d component%s (main %.1f%% of area), %d boundary "
      "edges, %s; removed %d degenerate + %d duplicate faces; %d unreferenced vertices",
      name, num_vertices, num_faces, num_components, num_components == 1 ? "" : "s",
      100.0 * main_component_area_fraction, boundary_edges,
      is_manifold() ? "manifold"
                    : absl::StrFormat("non-manifold (%d edges, %d vertices)",
                                      non_manifold_edges, non_manifold_vertices),
      degenerate_faces_removed, duplicate_faces_removed, unreferenced_vertices);
}

std::string MeshReport::FullReport() const {
  std::string out;
  auto line = [&](absl::string_view key, auto value) {
    absl::StrAppend(&out, key, ": ", value, "\n");
  };
  line("name", name);
  line("format", format);
  line("num_vertices", num_vertices);
  line("num_faces", num_faces);
  line("input_faces", input_faces);
  line("polygons_triangulated", polygons_triangulated);
  line("stl_corners_merged", stl_corners_merged);
  line("degenerate_faces_removed", degenerate_faces_removed);
  line("duplicate_faces_removed", duplicate_faces_removed);
  line("unreferenced_vertices", unreferenced_vertices);
  line("boundary_edges", boundary_edges);
  line("non_manifold_edges", non_manifold_edges);
  line("non_manifold_vertices", non_manifold_vertices);
  line("inconsistently_oriented_edges", inconsistently_oriented_edges);
  line("num_components", num_components);
  line("surface_area", surface_area);
  line("main_component_area_fraction", main_component_area_fraction);
  return out;
}

}  // namespace cmaps
