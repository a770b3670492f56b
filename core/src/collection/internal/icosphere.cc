// Geodesic icosphere construction and mesh vertex adjacency.
#include "collection/internal/icosphere.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace cmaps::collection_internal {
namespace {

int GridSize(int f) { return (f + 1) * (f + 2) / 2; }

// Index of grid point (i, j), i + j <= f, inside a face's block: row j holds
// f + 1 - j points.
int GridIndex(int f, int i, int j) { return j * (f + 1) - j * (j - 1) / 2 + i; }

}  // namespace

Icosphere::Icosphere(int frequency) : frequency_(std::max(frequency, 1)) {
  const int f = frequency_;
  const double phi = std::numbers::phi;
  const double raw[12][3] = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                             {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                             {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (int c = 0; c < 12; ++c) {
    corners_[c] = Eigen::Vector3d(raw[c][0], raw[c][1], raw[c][2]).normalized();
  }
  // Faces: the triples of mutually adjacent corners (edge length 2 before
  // normalisation), oriented outwards.
  const double edge = (corners_[0] - corners_[1]).norm();
  auto adjacent = [&](int a, int b) {
    return std::abs((corners_[a] - corners_[b]).norm() - edge) < 1e-9;
  };
  int count = 0;
  for (int a = 0; a < 12; ++a) {
    for (int b = a + 1; b < 12; ++b) {
      for (int c = b + 1; c < 12; ++c) {
        if (!adjacent(a, b) || !adjacent(b, c) || !adjacent(a, c)) continue;
        std::array<int, 3> face = {a, b, c};
        const Eigen::Vector3d n =
            (corners_[b] - corners_[a]).cross(corners_[c] - corners_[a]);
        if (n.dot(corners_[a] + corners_[b] + corners_[c]) < 0)
          std::swap(face[1], face[2]);
        corner_faces_[count++] = face;
      }
    }
  }
  // Vertices: grid point (i, j) of face (A, B, C) has integer weights
  // (f - i - j, i, j) on its corners; points shared by faces have the same weights
  // on the same corners, which is the key that merges them.
  std::map<std::array<int, 6>, int> ids;
  std::vector<Eigen::Vector3d> points;
  grid_ids_.assign(20 * GridSize(f), -1);
  for (int t = 0; t < 20; ++t) {
    const auto& corner = corner_faces_[t];
    for (int j = 0; j <= f; ++j) {
      for (int i = 0; i + j <= f; ++i) {
        std::array<std::pair<int, int>, 3> terms = {std::pair{corner[0], f - i - j},
                                                    std::pair{corner[1], i},
                                                    std::pair{corner[2], j}};
        for (auto& term : terms) {
          if (term.second == 0) term = {-1, 0};
        }
        std::sort(terms.begin(), terms.end());
        const std::array<int, 6> key = {terms[0].first, terms[0].second,
                                        terms[1].first, terms[1].second,
                                        terms[2].first, terms[2].second};
        auto [it, inserted] = ids.emplace(key, static_cast<int>(points.size()));
        if (inserted) {
          const Eigen::Vector3d p = (f - i - j) * corners_[corner[0]] +
                                    i * corners_[corner[1]] + j * corners_[corner[2]];
          points.push_back(p.normalized());
        }
        grid_ids_[t * GridSize(f) + GridIndex(f, i, j)] = it->second;
      }
    }
  }
  vertices_.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) vertices_.row(v) = points[v];

  faces_.resize(20 * f * f, 3);
  int next = 0;
  for (int t = 0; t < 20; ++t) {
    for (int j = 0; j < f; ++j) {
      for (int i = 0; i + j < f; ++i) {
        faces_.row(next++) << GridVertex(t, i, j), GridVertex(t, i + 1, j),
            GridVertex(t, i, j + 1);
        if (i + j + 1 < f) {
          faces_.row(next++) << GridVertex(t, i + 1, j), GridVertex(t, i + 1, j + 1),
              GridVertex(t, i, j + 1);
        }
      }
    }
  }
}

int Icosphere::GridVertex(int face, int i, int j) const {
  return grid_ids_[face * GridSize(frequency_) + GridIndex(frequency_, i, j)];
}

Adjacency BuildAdjacency(int num_vertices, const Eigen::MatrixX3i& faces) {
  std::vector<std::vector<int>> lists(num_vertices);
  for (int f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = faces(f, c), b = faces(f, (c + 1) % 3);
      lists[a].push_back(b);
      lists[b].push_back(a);
    }
  }
  Adjacency adjacency;
  adjacency.offsets.assign(num_vertices + 1, 0);
  for (int v = 0; v < num_vertices; ++v) {
    std::sort(lists[v].begin(), lists[v].end());
    lists[v].erase(std::unique(lists[v].begin(), lists[v].end()), lists[v].end());
    adjacency.offsets[v + 1] = adjacency.offsets[v] + static_cast<int>(lists[v].size());
  }
  adjacency.ids.reserve(adjacency.offsets.back());
  for (const auto& list : lists)
    adjacency.ids.insert(adjacency.ids.end(), list.begin(), list.end());
  return adjacency;
}

}  // namespace cmaps::collection_internal
