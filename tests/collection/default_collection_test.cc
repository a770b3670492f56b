// Tests of the default collection: determinism, valid and distinct meshes, even edge
// lengths, ground truth that points at the same surface point on every shape, and the
// near-isometry and left-right symmetry that make it a correspondence benchmark. The
// distances used to check the geometry are computed here, independently of the
// generator (Dijkstra over mesh edges, Euclidean distances).
#include "cmaps/collection/default_collection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <set>

#include "cmaps/eval/ground_truth.h"

namespace cmaps {
namespace {

// Small, fast options for tests that do not need the full default collection.
DefaultCollectionOptions SmallOptions() {
  DefaultCollectionOptions options;
  options.num_shapes = 8;
  options.min_vertices = 1500;
  options.max_vertices = 2000;
  options.num_template_points = 300;
  return options;
}

std::vector<std::vector<int>> Neighbors(const TriangleMesh& mesh) {
  std::vector<std::set<int>> sets(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      sets[mesh.faces(f, c)].insert(mesh.faces(f, (c + 1) % 3));
      sets[mesh.faces(f, (c + 1) % 3)].insert(mesh.faces(f, c));
    }
  }
  std::vector<std::vector<int>> lists;
  for (const auto& s : sets) lists.emplace_back(s.begin(), s.end());
  return lists;
}

// Shortest paths along edges: an upper bound of the geodesic within a few percent on
// these even meshes, the same bias on every shape.
std::vector<double> EdgeDistances(const TriangleMesh& mesh,
                                  const std::vector<std::vector<int>>& neighbors,
                                  int source) {
  std::vector<double> d(mesh.num_vertices(), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[source] = 0.0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [dist, v] = queue.top();
    queue.pop();
    if (dist > d[v]) continue;
    for (const int w : neighbors[v]) {
      const double nd = dist + (mesh.vertices.row(v) - mesh.vertices.row(w)).norm();
      if (nd < d[w]) {
        d[w] = nd;
        queue.push({nd, w});
      }
    }
  }
  return d;
}

std::vector<double> EdgeLengths(const TriangleMesh& mesh) {
  std::vector<double> lengths;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(f, c), b = mesh.faces(f, (c + 1) % 3);
      if (a < b) lengths.push_back((mesh.vertices.row(a) - mesh.vertices.row(b)).norm());
    }
  }
  std::sort(lengths.begin(), lengths.end());
  return lengths;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))];
}

// The full default collection and a small quadruped one, generated once per process
// on first use (ctest runs every test in its own process, so the checks on them are
// grouped into few tests).
const GeneratedCollection& Humans() {
  static const GeneratedCollection* const collection = [] {
    absl::StatusOr<GeneratedCollection> c = GenerateDefaultCollection();
    EXPECT_TRUE(c.ok()) << c.status();
    return new GeneratedCollection(c.ok() ? *std::move(c) : GeneratedCollection{});
  }();
  return *collection;
}

const GeneratedCollection& Animals() {
  static const GeneratedCollection* const collection = [] {
    DefaultCollectionOptions options = SmallOptions();
    options.figure = FigureKind::kQuadruped;
    absl::StatusOr<GeneratedCollection> c = GenerateDefaultCollection(options);
    EXPECT_TRUE(c.ok()) << c.status();
    return new GeneratedCollection(c.ok() ? *std::move(c) : GeneratedCollection{});
  }();
  return *collection;
}

std::vector<const GeneratedCollection*> Both() { return {&Humans(), &Animals()}; }

TEST(DefaultCollectionTest, FigureNamesSortInGenerationOrder) {
  EXPECT_EQ(FigureName(7, 12), "figure_07");
  EXPECT_EQ(FigureName(99, 100), "figure_99");
  EXPECT_EQ(FigureName(7, 101), "figure_007");
  EXPECT_EQ(FigureName(999, 1000), "figure_999");
  for (const int n : {8, 100, 101, 1000}) {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back(FigureName(i, n));
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end())) << n;
  }
}

TEST(DefaultCollectionOptionsTest, DefaultsValidateAndBadValuesDoNot) {
  EXPECT_TRUE(DefaultCollectionOptions{}.Validate().ok());
  auto with = [](auto change) {
    DefaultCollectionOptions options;
    change(options);
    return options.Validate().ok();
  };
  EXPECT_FALSE(with([](auto& o) { o.num_shapes = 7; }));
  EXPECT_FALSE(with([](auto& o) { o.num_shapes = 1001; }));
  EXPECT_TRUE(with([](auto& o) { o.num_shapes = 1000; }));
  EXPECT_FALSE(with([](auto& o) { o.num_template_points = 0; }));
  EXPECT_FALSE(with([](auto& o) { o.min_vertices = 3000, o.max_vertices = 2000; }));
  EXPECT_FALSE(with([](auto& o) { o.min_vertices = 10; }));
  EXPECT_FALSE(with([](auto& o) { o.max_vertices = 1000000; }));
  EXPECT_FALSE(with([](auto& o) { o.pose_amplitude = 2.0; }));
  EXPECT_FALSE(with([](auto& o) { o.pose_amplitude = std::nan(""); }));
  DefaultCollectionOptions bad;
  bad.num_shapes = 3;
  EXPECT_EQ(GenerateDefaultCollection(bad).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(DefaultCollectionDeterminismTest, SameSeedSameShapesWhateverTheCount) {
  DefaultCollectionOptions options = SmallOptions();
  options.num_template_points = 101;  // odd: one point on the symmetry plane
  absl::StatusOr<GeneratedCollection> a = GenerateDefaultCollection(options);
  options.num_shapes = 9;
  absl::StatusOr<GeneratedCollection> b = GenerateDefaultCollection(options);
  options.num_shapes = 8;
  options.seed = 7;
  absl::StatusOr<GeneratedCollection> c = GenerateDefaultCollection(options);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->meshes.size(), 8u);
  ASSERT_EQ(b->meshes.size(), 9u);
  for (int s = 0; s < 8; ++s) {
    EXPECT_EQ(a->meshes[s].name, b->meshes[s].name);
    EXPECT_EQ(a->meshes[s].vertices, b->meshes[s].vertices) << s;
    EXPECT_EQ(a->meshes[s].faces, b->meshes[s].faces) << s;
    EXPECT_EQ(a->ground_truth[s].template_to_vertex,
              b->ground_truth[s].template_to_vertex);
    EXPECT_EQ(a->ground_truth[s].template_to_vertex_mirrored,
              b->ground_truth[s].template_to_vertex_mirrored);
    EXPECT_FALSE(a->meshes[s].vertices.rows() == c->meshes[s].vertices.rows() &&
                 a->meshes[s].vertices == c->meshes[s].vertices);
  }
  EXPECT_EQ(a->template_mirror.back(), 100);  // the odd point is its own mirror
}

void CheckClosedOrientedManifoldsWithoutDegenerateFaces() {
  for (const GeneratedCollection* collection : Both()) {
    for (const TriangleMesh& mesh : collection->meshes) {
      SCOPED_TRACE(mesh.name);
      ASSERT_GE(mesh.num_vertices(), 1400);
      ASSERT_LE(mesh.num_vertices(), 5300);
      ASSERT_GE(mesh.faces.minCoeff(), 0);
      ASSERT_LT(mesh.faces.maxCoeff(), mesh.num_vertices());
      // Every directed edge once, with its reverse: a closed, oriented 2-manifold.
      std::map<std::pair<int, int>, int> directed;
      for (int f = 0; f < mesh.num_faces(); ++f) {
        for (int c = 0; c < 3; ++c)
          ++directed[{mesh.faces(f, c), mesh.faces(f, (c + 1) % 3)}];
      }
      for (const auto& [edge, count] : directed) {
        ASSERT_EQ(count, 1);
        ASSERT_EQ(directed.count({edge.second, edge.first}), 1u);
      }
      const int num_edges = static_cast<int>(directed.size()) / 2;
      EXPECT_EQ(mesh.num_vertices() - num_edges + mesh.num_faces(), 2);  // a sphere
      // Every vertex used; no degenerate triangle; outward (positive volume).
      std::vector<bool> used(mesh.num_vertices(), false);
      double min_area = INFINITY, volume = 0.0;
      for (int f = 0; f < mesh.num_faces(); ++f) {
        for (int c = 0; c < 3; ++c) used[mesh.faces(f, c)] = true;
        min_area = std::min(min_area, FaceArea(mesh, f));
        const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
        const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
        const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
        volume += a.dot(b.cross(c)) / 6.0;
      }
      EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
      const double mean_area = SurfaceArea(mesh) / mesh.num_faces();
      EXPECT_GT(min_area, 0.02 * mean_area);
      EXPECT_GT(volume, 0.0);
    }
  }
}

void CheckEdgeLengthsAreEven() {
  for (const GeneratedCollection* collection : Both()) {
    for (const TriangleMesh& mesh : collection->meshes) {
      const std::vector<double> lengths = EdgeLengths(mesh);
      const double p1 = lengths[lengths.size() / 100];
      const double p99 = lengths[lengths.size() * 99 / 100];
      // Measured: max/min <= 8, p99/p1 <= 2.1 (FAUST5k's own meshes: about 20 and 8).
      EXPECT_LT(lengths.back() / lengths.front(), 12.0) << mesh.name;
      EXPECT_LT(p99 / p1, 3.0) << mesh.name;
    }
  }
}

void CheckNoTwoShapesShareConnectivityOrVertexIds() {
  const GeneratedCollection& c = Humans();
  std::set<int> counts;
  for (size_t a = 0; a < c.meshes.size(); ++a) {
    counts.insert(c.meshes[a].num_vertices());
    for (size_t b = a + 1; b < c.meshes.size(); ++b) {
      EXPECT_FALSE(c.meshes[a].faces.rows() == c.meshes[b].faces.rows() &&
                   c.meshes[a].faces == c.meshes[b].faces);
      // The identity map is not the ground truth.
      int same = 0;
      for (int k = 0; k < c.ground_truth[a].num_template_points(); ++k) {
        same += c.ground_truth[a].template_to_vertex[k] ==
                c.ground_truth[b].template_to_vertex[k];
      }
      EXPECT_LT(same, c.ground_truth[a].num_template_points() / 50) << a << " " << b;
    }
  }
  EXPECT_GE(counts.size(), c.meshes.size() - 1);  // vertex counts drawn in [1500, 5000]
}

TEST(DefaultCollectionTest, GroundTruthIsValidAndSitsOnTheTemplatePoints) {
  for (const GeneratedCollection* collection : Both()) {
    const int num_points = static_cast<int>(collection->template_mirror.size());
    for (int k = 0; k < num_points; ++k) {
      ASSERT_EQ(collection->template_mirror[collection->template_mirror[k]], k);
    }
    for (size_t s = 0; s < collection->meshes.size(); ++s) {
      const TriangleMesh& mesh = collection->meshes[s];
      const ShapeGroundTruth& truth = collection->ground_truth[s];
      SCOPED_TRACE(mesh.name);
      ASSERT_EQ(truth.num_template_points(), num_points);
      ASSERT_TRUE(truth.template_to_vertex_mirrored.has_value());
      const double longest = EdgeLengths(mesh).back();
      std::set<int> distinct;
      for (int k = 0; k < num_points; ++k) {
        const int v = truth.template_to_vertex[k];
        ASSERT_GE(v, 0);
        ASSERT_LT(v, mesh.num_vertices());
        distinct.insert(v);
        EXPECT_EQ((*truth.template_to_vertex_mirrored)[k],
                  truth.template_to_vertex[collection->template_mirror[k]]);
        // The vertex is within an edge of the exact template point on this surface.
        const double gap =
            (mesh.vertices.row(v) - collection->template_positions[s].row(k)).norm();
        EXPECT_LT(gap, longest) << k;
      }
      // Spread over the surface, not clumped (K random points into #V vertices).
      EXPECT_GT(distinct.size(), 0.55 * num_points);
    }
  }
}

void CheckPosesAreNearlyIsometric() {
  // Geodesic distances between template points, normalised by sqrt(area), agree
  // across shapes; nearby points keep their Euclidean distances (local isometry).
  for (const GeneratedCollection* collection : Both()) {
    const int num_points = static_cast<int>(collection->template_mirror.size());
    const int num_sources = 12;
    std::vector<std::vector<double>> field(collection->meshes.size());  // sources x K
    std::vector<double> scale;
    for (size_t s = 0; s < collection->meshes.size(); ++s) {
      const TriangleMesh& mesh = collection->meshes[s];
      const auto neighbors = Neighbors(mesh);
      scale.push_back(std::sqrt(SurfaceArea(mesh)));
      for (int i = 0; i < num_sources; ++i) {
        const int source_point = i * num_points / num_sources;
        const std::vector<double> d =
            EdgeDistances(mesh, neighbors,
                          collection->ground_truth[s].template_to_vertex[source_point]);
        for (int k = 0; k < num_points; ++k) {
          field[s].push_back(d[collection->ground_truth[s].template_to_vertex[k]] /
                             scale[s]);
        }
      }
    }
    std::vector<double> relative, local;
    for (size_t s = 1; s < collection->meshes.size(); ++s) {
      for (size_t e = 0; e < field[0].size(); ++e) {
        if (field[0][e] > 0.1)
          relative.push_back(std::abs(field[s][e] / field[0][e] - 1.0));
      }
      for (int i = 0; i < num_points; i += 3) {
        for (int j = i + 1; j < num_points; ++j) {
          const auto& p0 = collection->template_positions[0];
          const auto& ps = collection->template_positions[s];
          const double d0 = (p0.row(i) - p0.row(j)).norm() / scale[0];
          if (d0 > 0.04 || d0 < 0.01) continue;
          local.push_back(((ps.row(i) - ps.row(j)).norm() / scale[s]) / d0);
        }
      }
    }
    // Measured: median 0.033, 90th percentile 0.088 (edge paths on two different
    // meshes of the same surface already differ by about 0.02).
    EXPECT_LT(Median(relative), 0.06);
    EXPECT_LT(Quantile(relative, 0.9), 0.15);
    ASSERT_GT(local.size(), 100u);
    EXPECT_GT(Quantile(local, 0.05), 0.8);
    EXPECT_LT(Quantile(local, 0.95), 1.25);
  }
}

void CheckMirroredPairsMapToMirroredPairs() {
  for (const GeneratedCollection* collection : Both()) {
    const int num_points = static_cast<int>(collection->template_mirror.size());
    const std::vector<int>& mirror = collection->template_mirror;
    for (size_t s = 0; s < collection->meshes.size(); ++s) {
      const TriangleMesh& mesh = collection->meshes[s];
      const ShapeGroundTruth& truth = collection->ground_truth[s];
      const auto neighbors = Neighbors(mesh);
      const double scale = std::sqrt(SurfaceArea(mesh));
      std::vector<double> relative, self_distance;
      for (int i = 0; i < num_points; i += num_points / 10) {
        const auto d = EdgeDistances(mesh, neighbors, truth.template_to_vertex[i]);
        const auto dm =
            EdgeDistances(mesh, neighbors, truth.template_to_vertex[mirror[i]]);
        self_distance.push_back(d[truth.template_to_vertex[mirror[i]]] / scale);
        for (int j = 0; j < num_points; ++j) {
          const double a = d[truth.template_to_vertex[j]];
          const double b = dm[truth.template_to_vertex[mirror[j]]];
          if (a > 0.1 * scale) relative.push_back(std::abs(b / a - 1.0));
        }
      }
      // Intrinsic symmetry: d(i, j) = d(mirror i, mirror j) on every pose.
      // Measured: median 0.016..0.044, 90th percentile 0.047..0.116.
      EXPECT_LT(Median(relative), 0.06) << mesh.name;
      EXPECT_LT(Quantile(relative, 0.9), 0.15) << mesh.name;
      // The mirror is a real flip: points move, on average far.
      double mean_self = 0.0;
      for (const double d : self_distance) mean_self += d / self_distance.size();
      EXPECT_GT(mean_self, 0.05) << mesh.name;
      int moved = 0;
      for (int k = 0; k < num_points; ++k) {
        moved += (*truth.template_to_vertex_mirrored)[k] != truth.template_to_vertex[k];
      }
      EXPECT_GT(moved, 0.9 * num_points) << mesh.name;
      if (collection->symmetric_pose[s]) {
        // Symmetric poses are extrinsically symmetric too.
        const auto& p = collection->template_positions[s];
        double worst = 0.0;
        for (int i = 0; i < num_points; i += 7) {
          for (int j = 0; j < num_points; j += 5) {
            worst =
                std::max(worst, std::abs((p.row(i) - p.row(j)).norm() -
                                         (p.row(mirror[i]) - p.row(mirror[j])).norm()));
          }
        }
        EXPECT_LT(worst, 1e-6 * scale) << mesh.name;
      }
    }
  }
}

TEST(DefaultCollectionTest, RestPosesShareTheSurface) {
  // Without pose and similarity, every shape is the rest figure: the template points
  // lie at the same place on all of them, and the meshes still differ.
  DefaultCollectionOptions options = SmallOptions();
  options.pose_amplitude = 0.0;
  options.random_similarity = false;
  absl::StatusOr<GeneratedCollection> rest = GenerateDefaultCollection(options);
  ASSERT_TRUE(rest.ok()) << rest.status();
  for (size_t s = 1; s < rest->meshes.size(); ++s) {
    EXPECT_LT(
        (rest->template_positions[s] - rest->template_positions[0]).cwiseAbs().maxCoeff(),
        1e-12);
    EXPECT_NE(rest->meshes[s].num_vertices(), 0);
  }
  // The rest figure is upright and symmetric about x = 0.
  const Eigen::MatrixX3d& p = rest->template_positions[0];
  for (int k = 0; k < p.rows(); ++k) {
    const int m = rest->template_mirror[k];
    EXPECT_NEAR(p(k, 0), -p(m, 0), 1e-12);
    EXPECT_NEAR(p(k, 1), p(m, 1), 1e-12);
  }
}

TEST(DefaultCollectionTest, WritesTheFaust5kLayout) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "cmaps_default_collection";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WriteCollection(Animals(), dir).ok());
  for (size_t s = 0; s < Animals().meshes.size(); ++s) {
    const TriangleMesh& mesh = Animals().meshes[s];
    std::ifstream off(dir / (mesh.name + ".off"));
    std::string magic;
    int num_vertices = 0, num_faces = 0;
    off >> magic >> num_vertices >> num_faces;
    EXPECT_EQ(magic, "OFF");
    EXPECT_EQ(num_vertices, mesh.num_vertices());
    EXPECT_EQ(num_faces, mesh.num_faces());
    absl::StatusOr<ShapeGroundTruth> read =
        ReadTemplateGroundTruth(dir, mesh.name, mesh.num_vertices());
    ASSERT_TRUE(read.ok()) << read.status();
    EXPECT_EQ(read->template_to_vertex, Animals().ground_truth[s].template_to_vertex);
    EXPECT_EQ(read->template_to_vertex_mirrored,
              Animals().ground_truth[s].template_to_vertex_mirrored);
    // 1-based on disk.
    std::ifstream vts(dir / "corres" / (mesh.name + ".vts"));
    int first = 0;
    vts >> first;
    EXPECT_EQ(first, Animals().ground_truth[s].template_to_vertex[0] + 1);
  }
  std::filesystem::remove_all(dir);
}

TEST(DefaultCollectionTest, MeshesAreValidEvenAndDistinct) {
  CheckClosedOrientedManifoldsWithoutDegenerateFaces();
  CheckEdgeLengthsAreEven();
  CheckNoTwoShapesShareConnectivityOrVertexIds();
}

TEST(DefaultCollectionTest, NearlyIsometricAndMirrorSymmetric) {
  CheckPosesAreNearlyIsometric();
  CheckMirroredPairsMapToMirroredPairs();
}

}  // namespace
}  // namespace cmaps
