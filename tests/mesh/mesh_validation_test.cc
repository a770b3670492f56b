// ValidateAndClean, ConnectedComponents and MeshReport: every case of the policy on
// hand-built meshes (in memory and through every file format), and randomized
// cross-checks against brute-force reference computations.
#include "cmaps/mesh/mesh_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using test::Soup;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

absl::StatusOr<TriangleMesh> Validate(const Soup& soup, MeshReport* report) {
  return ValidateAndClean(test::ToMesh(soup, "m"), report);
}

// A triangle soup written in every format that can hold it exactly, loaded back.
struct Loaded {
  std::string format;
  absl::StatusOr<TriangleMesh> mesh;
  MeshReport report;
};

// `stl`: also through STL (only when the STL numbering, first appearance, is the
// soup's own and every vertex is used).
std::vector<Loaded> LoadInEveryFormat(const Soup& soup, bool stl) {
  std::vector<std::pair<std::string, std::string>> files = {
      {"m.off", test::ToOff(soup)},
      {"m.obj", test::ToObj(soup)},
      {"a.ply", test::ToPly(soup, test::PlyEncoding::kAscii, {"double"})},
      {"l.ply", test::ToPly(soup, test::PlyEncoding::kLittleEndian, {"double"})},
      {"b.ply", test::ToPly(soup, test::PlyEncoding::kBigEndian, {"double"})}};
  if (stl) {
    files.push_back({"a.stl", test::ToStlAscii(soup)});
    files.push_back({"b.stl", test::ToStlBinary(soup)});
  }
  std::vector<Loaded> loaded;
  for (const auto& [name, bytes] : files) {
    Loaded l{name, absl::InternalError("unset"), {}};
    l.mesh = LoadMesh(test::WriteFile(name, bytes), {}, &l.report);
    loaded.push_back(std::move(l));
  }
  return loaded;
}

TEST(MeshValidationTest, CleanTetrahedron) {
  MeshReport report;
  const auto mesh = Validate(test::Tetrahedron(), &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, test::Tetrahedron());
  EXPECT_EQ(report.name, "m");
  EXPECT_EQ(report.num_vertices, 4);
  EXPECT_EQ(report.num_faces, 4);
  EXPECT_EQ(report.degenerate_faces_removed, 0);
  EXPECT_EQ(report.duplicate_faces_removed, 0);
  EXPECT_EQ(report.unreferenced_vertices, 0);
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.non_manifold_edges, 0);
  EXPECT_EQ(report.non_manifold_vertices, 0);
  EXPECT_EQ(report.inconsistently_oriented_edges, 0);
  EXPECT_EQ(report.num_components, 1);
  EXPECT_TRUE(report.is_manifold());
  EXPECT_DOUBLE_EQ(report.surface_area, 1.5 + std::sqrt(3.0) / 2.0);
  EXPECT_DOUBLE_EQ(report.main_component_area_fraction, 1.0);
}

TEST(MeshValidationTest, NullReportIsAllowed) {
  EXPECT_TRUE(ValidateAndClean(test::ToMesh(test::Tetrahedron()), nullptr).ok());
}

TEST(MeshValidationTest, NonManifoldEdgeIsAcceptedAndCounted) {
  // Three triangles on the edge (0, 1).
  const Soup soup = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                     {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
  for (const Loaded& l : LoadInEveryFormat(soup, /*stl=*/true)) {
    SCOPED_TRACE(l.format);
    ASSERT_TRUE(l.mesh.ok()) << l.mesh.status();
    test::ExpectMeshIs(*l.mesh, soup);  // nothing duplicated or dropped
    EXPECT_EQ(l.report.non_manifold_edges, 1);
    EXPECT_EQ(l.report.non_manifold_vertices, 0);
    EXPECT_EQ(l.report.boundary_edges, 6);
    EXPECT_FALSE(l.report.is_manifold());
    EXPECT_EQ(l.report.num_components, 1);
  }
}

TEST(MeshValidationTest, BowTieKeepsTheFileIds) {
  // Two triangles sharing only vertex 0: a non-manifold vertex. OpenMesh would append
  // a copy of vertex 0; cmaps keeps the five vertices of the file.
  const Soup soup = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}},
                     {{0, 1, 2}, {0, 3, 4}}};
  for (const Loaded& l : LoadInEveryFormat(soup, /*stl=*/true)) {
    SCOPED_TRACE(l.format);
    ASSERT_TRUE(l.mesh.ok()) << l.mesh.status();
    test::ExpectMeshIs(*l.mesh, soup);
    EXPECT_EQ(l.report.num_vertices, 5);
    EXPECT_EQ(l.report.non_manifold_vertices, 1);
    EXPECT_EQ(l.report.non_manifold_edges, 0);
    EXPECT_EQ(l.report.num_components, 1);  // connected through the shared vertex
  }
}

TEST(MeshValidationTest, DegenerateFacesAreRemovedAndCounted) {
  // Face 1 repeats an index, face 2 is flat (vertex 3 on the line 0-1), face 3 is a
  // real sliver (height 2^-20, exact in
  // float for STL) and stays.
  const Soup soup = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0, 0}, {0.5, 0x1p-20, 0}},
                     {{0, 1, 2}, {0, 0, 1}, {0, 3, 1}, {0, 1, 4}}};
  const Soup kept = {soup.vertices, {{0, 1, 2}, {0, 1, 4}}};
  for (const Loaded& l : LoadInEveryFormat(soup, /*stl=*/true)) {
    SCOPED_TRACE(l.format);
    ASSERT_TRUE(l.mesh.ok()) << l.mesh.status();
    test::ExpectMeshIs(*l.mesh, kept);
    EXPECT_EQ(l.report.degenerate_faces_removed, 2);
    EXPECT_EQ(l.report.input_faces, 4);
    EXPECT_EQ(l.report.unreferenced_vertices, 1);  // vertex 3, only in a removed face
  }
}

TEST(MeshValidationTest, DegenerateThresholdIsRelativeToTheLongestEdge) {
  // Area / longest edge^2 = h / 2 for a base of length 1 and height h; the threshold
  // is 1e-12, so h = 1e-13 is degenerate and h = 1e-11 is not, at any scale.
  for (double scale : {1e-6, 1.0, 1e6}) {
    for (double h : {1e-13, 1e-11}) {
      const Soup soup = {
          {{0, 0, 0}, {scale, 0, 0}, {0.5 * scale, h * scale, 0}, {0, scale, 0}},
          {{0, 1, 2}, {0, 1, 3}}};
      MeshReport report;
      ASSERT_TRUE(Validate(soup, &report).ok());
      EXPECT_EQ(report.degenerate_faces_removed, h < 1e-12 ? 1 : 0)
          << "scale " << scale << " h " << h;
    }
  }
}

TEST(MeshValidationTest, DuplicateFacesAreRemovedInAnyOrderOrOrientation) {
  const Soup soup = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                     {{0, 1, 2}, {1, 2, 0}, {0, 1, 3}, {2, 1, 0}}};
  MeshReport report;
  const auto mesh = Validate(soup, &report);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  test::ExpectMeshIs(*mesh, {soup.vertices, {{0, 1, 2}, {0, 1, 3}}});
  EXPECT_EQ(report.duplicate_faces_removed, 2);
  EXPECT_EQ(report.non_manifold_edges, 0);  // the copies would have made (0,1) one
}

TEST(MeshValidationTest, UnreferencedVerticesAreKeptAndNeverInAComponent) {
  Soup soup = test::Tetrahedron();
  soup.vertices.insert(soup.vertices.begin() + 2, {9, 9, 9});  // new vertex 2
  for (auto& f : soup.faces) {
    for (int& id : f) id += id >= 2 ? 1 : 0;
  }
  for (const Loaded& l : LoadInEveryFormat(soup, /*stl=*/false)) {
    SCOPED_TRACE(l.format);
    ASSERT_TRUE(l.mesh.ok()) << l.mesh.status();
    test::ExpectMeshIs(*l.mesh, soup);
    EXPECT_EQ(l.report.unreferenced_vertices, 1);
    EXPECT_EQ(l.report.num_components, 1);
    EXPECT_THAT(ConnectedComponents(*l.mesh), ElementsAre(0, 0, -1, 0, 0));
  }
}

TEST(MeshValidationTest, ComponentsAreOrderedByDecreasingArea) {
  // A triangle of area 0.5 first in the file, then a 2 x 2 square of area 4.
  const Soup soup = {
      {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}},
      {{0, 1, 2}, {3, 4, 5}, {3, 5, 6}}};
  for (const Loaded& l : LoadInEveryFormat(soup, /*stl=*/true)) {
    SCOPED_TRACE(l.format);
    ASSERT_TRUE(l.mesh.ok()) << l.mesh.status();
    EXPECT_EQ(l.report.num_components, 2);
    EXPECT_DOUBLE_EQ(l.report.main_component_area_fraction, 4.0 / 4.5);
    const std::vector<int> component = ConnectedComponents(*l.mesh);
    EXPECT_THAT(component, ElementsAre(1, 1, 1, 0, 0, 0, 0));
    EXPECT_THAT(ComponentAreas(*l.mesh, component), ElementsAre(4.0, 0.5));
  }
}

TEST(MeshValidationTest, EqualAreaComponentsAreOrderedBySmallestVertex) {
  const Soup soup = {{{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                     {{3, 4, 5}, {0, 1, 2}}};
  EXPECT_THAT(ConnectedComponents(test::ToMesh(soup)), ElementsAre(0, 0, 0, 1, 1, 1));
}

TEST(MeshValidationTest, OrientationAndBoundaryCounts) {
  MeshReport report;
  // Both faces run 0 -> 1.
  ASSERT_TRUE(
      Validate({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 1, 3}}},
               &report)
          .ok());
  EXPECT_EQ(report.inconsistently_oriented_edges, 1);
  EXPECT_EQ(report.boundary_edges, 4);
  ASSERT_TRUE(
      Validate({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, {{0, 1, 2}, {1, 0, 3}}},
               &report)
          .ok());
  EXPECT_EQ(report.inconsistently_oriented_edges, 0);
  ASSERT_TRUE(Validate(test::UnitCubeTriangles(), &report).ok());
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.inconsistently_oriented_edges, 0);
  EXPECT_DOUBLE_EQ(report.surface_area, 6.0);
}

TEST(MeshValidationTest, ReportIsResetBetweenCalls) {
  MeshReport report;
  report.non_manifold_edges = 17;
  report.boundary_edges = 99;
  ASSERT_TRUE(Validate(test::Tetrahedron(), &report).ok());
  EXPECT_EQ(report.non_manifold_edges, 0);
  EXPECT_EQ(report.boundary_edges, 0);
}

TEST(MeshValidationTest, FatalCasesNameTheMesh) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    Soup soup;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{{{0, 0, 0}, {1, nan, 0}, {0, 1, 0}}, {{0, 1, 2}}},
       "m: vertex 1 has a non-finite coordinate (1 nan 0)"},
      {{{{0, 0, 0}, {1, 0, 0}, {0, 1, -inf}}, {{0, 1, 2}}},
       "m: vertex 2 has a non-finite coordinate (0 1 -inf)"},
      {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}},
       "m: face 0 references vertex 3 but the mesh has 3 vertices"},
      {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, -1, 2}}},
       "m: face 1 references vertex -1 but the mesh has 3 vertices"},
      {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}}, "m: no faces"},
      {{{}, {{0, 1, 2}}}, "m: no vertices"},
      {{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}, {0, 0, 1}}},
       "m: all 2 faces are degenerate (zero area)"},
      {{{{0, 0, 0}, {1e200, 0, 0}, {0, 1e200, 0}}, {{0, 1, 2}}},
       "m: face 0 has a non-finite area"},
  };
  for (const Case& c : cases) {
    const auto result = Validate(c.soup, nullptr);
    ASSERT_FALSE(result.ok()) << c.message;
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(result.status().message()), HasSubstr(c.message));
  }
}

TEST(MeshValidationTest, ZeroAreaIsRefusedInEveryFormat) {
  // Both faces lie on the x axis.
  const Soup collinear = {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {2, 0, 0}},
                          {{0, 1, 2}, {0, 2, 3}}};
  for (const Loaded& l : LoadInEveryFormat(collinear, /*stl=*/true)) {
    SCOPED_TRACE(l.format);
    ASSERT_FALSE(l.mesh.ok());
    EXPECT_THAT(std::string(l.mesh.status().message()),
                HasSubstr(l.format + ": all 2 faces are degenerate (zero area)"));
  }
}

TEST(MeshValidationTest, ReportsReadWell) {
  MeshReport report;
  ASSERT_TRUE(Validate(test::Tetrahedron(), &report).ok());
  EXPECT_EQ(
      report.BriefReport(),
      "m: 4 vertices, 4 faces, 1 component (main 100.0% of area), 0 boundary edges, "
      "manifold; removed 0 degenerate + 0 duplicate faces; 0 unreferenced vertices");
  EXPECT_THAT(report.FullReport(), HasSubstr("num_faces: 4\n"));
  EXPECT_THAT(report.FullReport(), HasSubstr("non_manifold_vertices: 0\n"));
}

// ---- Randomized cross-checks against brute force -----------------------------------

// Random triangles with distinct corners on few vertices: many shared edges, fans,
// bow-ties, non-manifold edges, duplicates and several components.
Soup RandomSoup(std::mt19937& random, int num_vertices, int num_faces) {
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  std::uniform_int_distribution<int> vertex(0, num_vertices - 1);
  Soup soup;
  for (int v = 0; v < num_vertices; ++v) {
    soup.vertices.push_back({coordinate(random), coordinate(random), coordinate(random)});
  }
  for (int f = 0; f < num_faces; ++f) {
    int a = vertex(random), b = vertex(random), c = vertex(random);
    while (b == a) b = vertex(random);
    while (c == a || c == b) c = vertex(random);
    soup.faces.push_back({a, b, c});
  }
  return soup;
}

// Components by breadth-first search over vertex adjacency.
std::vector<int> ReferenceLabels(const TriangleMesh& mesh) {
  std::vector<std::set<int>> adjacent(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i != j) adjacent[mesh.faces(f, i)].insert(mesh.faces(f, j));
      }
    }
  }
  std::vector<int> label(mesh.num_vertices(), -1);
  int next = 0;
  for (int s = 0; s < mesh.num_vertices(); ++s) {
    if (label[s] != -1 || adjacent[s].empty()) continue;
    std::queue<int> queue;
    queue.push(s);
    label[s] = next;
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop();
      for (int w : adjacent[v]) {
        if (label[w] == -1) {
          label[w] = next;
          queue.push(w);
        }
      }
    }
    ++next;
  }
  return label;
}

// Non-manifold vertices by searching, at each vertex, the incident faces linked when
// they share a second vertex (hence an edge at v).
int ReferenceNonManifoldVertices(const TriangleMesh& mesh) {
  int count = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    std::vector<int> faces;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      if ((mesh.faces.row(f).array() == v).any()) faces.push_back(f);
    }
    if (faces.empty()) continue;
    std::vector<bool> seen(faces.size(), false);
    int groups = 0;
    for (size_t s = 0; s < faces.size(); ++s) {
      if (seen[s]) continue;
      ++groups;
      std::vector<size_t> stack = {s};
      seen[s] = true;
      while (!stack.empty()) {
        const size_t i = stack.back();
        stack.pop_back();
        for (size_t j = 0; j < faces.size(); ++j) {
          if (seen[j]) continue;
          int shared = 0;
          for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) {
              shared += mesh.faces(faces[i], a) == mesh.faces(faces[j], b);
            }
          }
          if (shared >= 2) {
            seen[j] = true;
            stack.push_back(j);
          }
        }
      }
    }
    if (groups > 1) ++count;
  }
  return count;
}

TEST(MeshValidationTest, RandomSoupsAgreeWithBruteForce) {
  std::mt19937 random(2012);
  // Totals over the trials: the soups must exercise every case, not just agree on 0.
  int total_duplicates = 0, total_non_manifold_edges = 0, total_non_manifold_vertices = 0,
      total_boundary = 0, several_components = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Soup soup = RandomSoup(random, 4 + trial % 13, 1 + trial % 23);
    // Reference duplicate count: faces whose vertex set appeared before.
    std::set<std::array<int, 3>> sets;
    int duplicates = 0;
    for (const auto& f : soup.faces) {
      std::array<int, 3> key = {f[0], f[1], f[2]};
      std::sort(key.begin(), key.end());
      duplicates += !sets.insert(key).second;
    }
    MeshReport report;
    const auto mesh = Validate(soup, &report);
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    ASSERT_EQ(report.degenerate_faces_removed, 0);  // generic random positions
    EXPECT_EQ(report.duplicate_faces_removed, duplicates);
    EXPECT_EQ(report.num_faces, static_cast<int>(sets.size()));

    // Edges by a map from the vertex pair to its faces, on the cleaned mesh.
    std::map<std::pair<int, int>, int> edge_faces;
    for (int f = 0; f < mesh->num_faces(); ++f) {
      for (int c = 0; c < 3; ++c) {
        const int a = mesh->faces(f, c), b = mesh->faces(f, (c + 1) % 3);
        ++edge_faces[{std::min(a, b), std::max(a, b)}];
      }
    }
    int boundary = 0, non_manifold = 0;
    for (const auto& [edge, n] : edge_faces) {
      boundary += n == 1;
      non_manifold += n >= 3;
    }
    EXPECT_EQ(report.boundary_edges, boundary);
    EXPECT_EQ(report.non_manifold_edges, non_manifold);
    EXPECT_EQ(report.non_manifold_vertices, ReferenceNonManifoldVertices(*mesh));

    // Components: the same partition as breadth-first search, ordered by area.
    const std::vector<int> component = ConnectedComponents(*mesh);
    const std::vector<int> reference = ReferenceLabels(*mesh);
    std::map<int, int> to_reference;
    std::vector<double> area;
    for (int v = 0; v < mesh->num_vertices(); ++v) {
      ASSERT_EQ(component[v] == -1, reference[v] == -1);
      if (component[v] == -1) continue;
      const auto [it, inserted] = to_reference.try_emplace(component[v], reference[v]);
      EXPECT_EQ(it->second, reference[v]) << "vertex " << v;
    }
    std::vector<double> reference_area(to_reference.size(), 0.0);
    for (int f = 0; f < mesh->num_faces(); ++f) {
      reference_area[component[mesh->faces(f, 0)]] += FaceArea(*mesh, f);
    }
    EXPECT_TRUE(std::is_sorted(reference_area.begin(), reference_area.end(),
                               std::greater<double>()));
    EXPECT_EQ(report.num_components, static_cast<int>(to_reference.size()));
    EXPECT_NEAR(report.main_component_area_fraction,
                reference_area[0] / SurfaceArea(*mesh), 1e-12);
    total_duplicates += report.duplicate_faces_removed;
    total_non_manifold_edges += report.non_manifold_edges;
    total_non_manifold_vertices += report.non_manifold_vertices;
    total_boundary += report.boundary_edges;
    several_components += report.num_components > 1;
  }
  EXPECT_GT(total_duplicates, 10);
  EXPECT_GT(total_non_manifold_edges, 10);
  EXPECT_GT(total_non_manifold_vertices, 10);
  EXPECT_GT(total_boundary, 10);
  EXPECT_GT(several_components, 10);
}

}  // namespace
}  // namespace cmaps
