// Meshes built in code for the tests and the preprocessing benchmark (no files from
// ../shared/data): two unit spheres (a subdivided octahedron, regular; a subdivided
// icosahedron, optionally jittered) and a deformed one, surfaces with analytic geodesic
// distances (plane, cylinder), irregular on purpose (jittered vertices, random
// diagonals, obtuse triangles), and rigid-motion helpers. Header-only, so that the
// benchmarks can use it without GoogleTest.
#ifndef CMAPS_TESTS_TESTING_MESHES_H_
#define CMAPS_TESTS_TESTING_MESHES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps::test {

// Unit sphere: an octahedron subdivided `levels` times, vertices projected to the sphere.
inline TriangleMesh OctahedronSphere(int levels, const std::string& name = "sphere") {
  std::vector<Eigen::Vector3d> v = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key = std::minmax(a, b);
      const auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoints[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : f) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({ab, b, bc});
      next.push_back({ca, bc, c});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  mesh.name = name;
  mesh.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i)
    mesh.vertices.row(static_cast<Eigen::Index>(i)) = v[i];
  mesh.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) {
    for (int k = 0; k < 3; ++k) mesh.faces(static_cast<Eigen::Index>(i), k) = f[i][k];
  }
  return mesh;
}

inline TriangleMesh FromLists(const std::vector<Eigen::Vector3d>& v,
                              const std::vector<std::array<int, 3>>& f) {
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) mesh.vertices.row(i) = v[i];
  mesh.faces.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) {
    mesh.faces.row(i) << f[i][0], f[i][1], f[i][2];
  }
  return mesh;
}

// Unit sphere: icosahedron with every face split into frequency^2 triangles, vertices
// projected to the sphere (10 f^2 + 2 vertices), then moved tangentially by up to
// `jitter` times the mean edge length.
inline TriangleMesh GeodesicSphere(int frequency, double jitter = 0.0, int seed = 1) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Eigen::Vector3d> ico = {{-1, phi, 0},  {1, phi, 0},   {-1, -phi, 0},
                                            {1, -phi, 0},  {0, -1, phi},  {0, 1, phi},
                                            {0, -1, -phi}, {0, 1, -phi},  {phi, 0, -1},
                                            {phi, 0, 1},   {-phi, 0, -1}, {-phi, 0, 1}};
  const int ico_faces[20][3] = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::vector<Eigen::Vector3d> verts;
  std::vector<std::array<int, 3>> faces;
  std::map<std::tuple<long long, long long, long long>, int> index;
  auto vertex = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d u = p.normalized();
    const auto key = std::make_tuple(std::llround(u.x() * 1e9), std::llround(u.y() * 1e9),
                                     std::llround(u.z() * 1e9));
    auto [it, inserted] = index.emplace(key, static_cast<int>(verts.size()));
    if (inserted) verts.push_back(u);
    return it->second;
  };
  const int n = frequency;
  for (const auto& f : ico_faces) {
    const Eigen::Vector3d a = ico[f[0]], b = ico[f[1]], c = ico[f[2]];
    std::vector<std::vector<int>> id(n + 1);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        id[i].push_back(vertex(a + (b - a) * i / n + (c - a) * j / n));
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n - i; ++j) {
        faces.push_back({id[i][j], id[i + 1][j], id[i][j + 1]});
        if (j + 1 < n - i)
          faces.push_back({id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
      }
    }
  }
  if (jitter > 0.0) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const double edge =
        std::sqrt(16.0 * std::numbers::pi / (std::sqrt(3.0) * faces.size()));
    for (Eigen::Vector3d& p : verts) {
      const Eigen::Vector3d r(uni(rng), uni(rng), uni(rng));
      p = (p + jitter * edge * (r - r.dot(p) * p)).normalized();
    }
  }
  return FromLists(verts, faces);
}

// [0, size]^2 in the plane z = 0: an n x n grid, interior vertices jittered by up to
// `jitter` cells, random diagonals. The domain stays convex, so the geodesic distance
// is the Euclidean one.
inline TriangleMesh JitteredPlane(int n, double size, double jitter, int seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double h = size / (n - 1);
  std::vector<Eigen::Vector3d> verts;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      double x = i * h, y = j * h;
      if (i > 0 && i < n - 1) x += jitter * h * uni(rng);
      if (j > 0 && j < n - 1) y += jitter * h * uni(rng);
      verts.emplace_back(x, y, 0.0);
    }
  }
  std::vector<std::array<int, 3>> faces;
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      if (coin(rng)) {
        faces.push_back({a, b, d});
        faces.push_back({a, d, c});
      } else {
        faces.push_back({a, b, c});
        faces.push_back({b, d, c});
      }
    }
  }
  return FromLists(verts, faces);
}

// Open cylinder of radius r and height h around the z axis: n_around x n_up grid with
// jittered angles and heights, random diagonals.
inline TriangleMesh JitteredCylinder(int n_around, int n_up, double r, double h,
                                     double jitter, int seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double dt = 2.0 * std::numbers::pi / n_around, dz = h / (n_up - 1);
  std::vector<Eigen::Vector3d> verts;
  for (int j = 0; j < n_up; ++j) {
    for (int i = 0; i < n_around; ++i) {
      const double t = i * dt + jitter * dt * uni(rng);
      double z = j * dz;
      if (j > 0 && j < n_up - 1) z += jitter * dz * uni(rng);
      verts.emplace_back(r * std::cos(t), r * std::sin(t), z);
    }
  }
  std::vector<std::array<int, 3>> faces;
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j + 1 < n_up; ++j) {
    for (int i = 0; i < n_around; ++i) {
      const int a = j * n_around + i, b = j * n_around + (i + 1) % n_around;
      const int c = a + n_around, d = b + n_around;
      if (coin(rng)) {
        faces.push_back({a, b, d});
        faces.push_back({a, d, c});
      } else {
        faces.push_back({a, b, c});
        faces.push_back({b, d, c});
      }
    }
  }
  return FromLists(verts, faces);
}

// A lumpy closed surface (a sphere pushed in and out smoothly): no symmetry, so
// farthest-point sampling has no ties.
inline TriangleMesh DeformedSphere(int frequency, int seed = 1) {
  TriangleMesh mesh = GeodesicSphere(frequency, 0.2, seed);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.vertices.row(v);
    const double bump = 1.0 + 0.25 * std::sin(3.0 * p.x() + 1.0) * std::cos(2.0 * p.y()) +
                        0.15 * std::sin(5.0 * p.z() + 0.5 * p.x());
    mesh.vertices.row(v) =
        (bump * p).transpose().cwiseProduct(Eigen::RowVector3d(1.0, 0.7, 1.3));
  }
  return mesh;
}

// x -> scale * R x + t.
inline TriangleMesh Transformed(TriangleMesh mesh, const Eigen::Matrix3d& rotation,
                                const Eigen::Vector3d& translation, double scale) {
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.vertices.row(v);
    mesh.vertices.row(v) = (scale * rotation * p + translation).transpose();
  }
  return mesh;
}

inline Eigen::Matrix3d SomeRotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-2.1, Eigen::Vector3d(-1, 0.5, 0.2).normalized()))
      .toRotationMatrix();
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_MESHES_H_
