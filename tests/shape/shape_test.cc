// PreprocessShape: invariance to rigid motion and uniform scale, the matrix against
// analytic distances and independent solves, Voronoi cells, the Euclidean mode, and
// meshes with several components, unreferenced vertices and degenerate faces.
#include "cmaps/shape/shape.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

#include "cmaps/mesh/mesh_io.h"
#include "cmaps/shape/geodesic_distance.h"
#include "testing/meshes.h"

namespace cmaps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Shape Preprocess(const TriangleMesh& mesh, PreprocessOptions options) {
  absl::StatusOr<Shape> shape = PreprocessShape(mesh, options);
  EXPECT_TRUE(shape.ok()) << shape.status();
  return *std::move(shape);
}

// Appends `b` to `a` (vertices and faces), shifted by `offset`.
TriangleMesh Concatenate(const TriangleMesh& a, const TriangleMesh& b,
                         const Eigen::RowVector3d& offset) {
  TriangleMesh mesh;
  mesh.vertices.resize(a.num_vertices() + b.num_vertices(), 3);
  mesh.vertices << a.vertices, (b.vertices.rowwise() + offset);
  mesh.faces.resize(a.num_faces() + b.num_faces(), 3);
  mesh.faces << a.faces, (b.faces.array() + a.num_vertices()).matrix();
  return mesh;
}

void ExpectValidMatrix(const Shape& shape) {
  const int m = shape.num_samples();
  ASSERT_EQ(shape.distances.rows(), m);
  ASSERT_EQ(shape.distances.cols(), m);
  for (int i = 0; i < m; ++i) {
    EXPECT_EQ(shape.distances(i, i), 0.0f);
    for (int j = 0; j < m; ++j) {
      EXPECT_EQ(shape.distances(i, j), shape.distances(j, i));
      if (i != j) {
        EXPECT_GT(shape.distances(i, j), 0.0f);
      }
    }
  }
  EXPECT_FLOAT_EQ(shape.max_distance, shape.distances.maxCoeff());
  EXPECT_EQ(static_cast<int>(shape.vertex_to_sample.size()), shape.mesh.num_vertices());
  for (int s : shape.vertex_to_sample) {
    EXPECT_GE(s, 0);
    EXPECT_LT(s, m);
  }
  EXPECT_EQ(std::set<int>(shape.samples.begin(), shape.samples.end()).size(), m);
}

TEST(PreprocessOptionsTest, Validate) {
  EXPECT_TRUE(PreprocessOptions{}.Validate().ok());
  EXPECT_TRUE(PreprocessOptions{.num_samples = 2}.Validate().ok());
  EXPECT_TRUE(PreprocessOptions{.num_samples = 8192}.Validate().ok());
  EXPECT_FALSE(PreprocessOptions{.num_samples = 8193}.Validate().ok());
  EXPECT_FALSE(PreprocessOptions{.num_samples = 1}.Validate().ok());
  EXPECT_FALSE(PreprocessOptions{.num_samples = 100001}.Validate().ok());
  EXPECT_FALSE(PreprocessOptions{.metric = static_cast<Metric>(7)}.Validate().ok());
}

// The unit sphere: normalised distances times sqrt(4 pi) are great-circle distances.
TEST(PreprocessShapeTest, SphereMatrixIsGreatCircleDistance) {
  const TriangleMesh sphere = test::GeodesicSphere(12, 0.2);
  const Shape shape = Preprocess(sphere, {.num_samples = 100});
  ExpectValidMatrix(shape);
  EXPECT_NEAR(shape.area, 4 * std::numbers::pi, 0.01 * 4 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(shape.scale, std::sqrt(shape.area));
  double sum_error = 0.0;
  int count = 0;
  for (int i = 0; i < 100; ++i) {
    for (int j = i + 1; j < 100; ++j) {
      const Eigen::Vector3d a = sphere.vertices.row(shape.samples[i]);
      const Eigen::Vector3d b = sphere.vertices.row(shape.samples[j]);
      const double exact = std::atan2(a.cross(b).norm(), a.dot(b));
      const double got = shape.distances(i, j) * shape.scale;
      EXPECT_NEAR(got, exact, 0.02 * exact);
      sum_error += std::abs(got - exact) / exact;
      ++count;
    }
  }
  EXPECT_LT(sum_error / count, 0.005);
  // 100 well-spread samples on the unit sphere: some sample lies within the covering
  // radius (about 0.2) of the antipode of another.
  EXPECT_GT(shape.max_distance * shape.scale, std::numbers::pi - 0.25);
  EXPECT_LT(shape.max_distance * shape.scale, std::numbers::pi * 1.01);
}

// Rows and cells against independent single-source solves.
TEST(PreprocessShapeTest, MatrixAndCellsMatchSingleSourceSolves) {
  const TriangleMesh mesh = test::DeformedSphere(10);
  const Shape shape = Preprocess(mesh, {.num_samples = 40});
  ExpectValidMatrix(shape);
  const GeodesicDistance g = GeodesicDistance::Create(mesh).value();
  std::vector<Eigen::VectorXd> fields;
  for (int s : shape.samples) {
    const int src[1] = {s};
    fields.push_back(g.DistancesFrom(src));
  }
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      const double expected =
          0.5 * (fields[i][shape.samples[j]] + fields[j][shape.samples[i]]) / shape.scale;
      EXPECT_NEAR(shape.distances(i, j), expected, 1e-6 * (1 + expected));
    }
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    int best = 0;
    for (int i = 1; i < 40; ++i) {
      if (fields[i][v] < fields[best][v]) best = i;
    }
    EXPECT_EQ(shape.vertex_to_sample[v], best) << v;
  }
}

TEST(PreprocessShapeTest, InvariantToRigidMotionAndUniformScale) {
  const TriangleMesh mesh = test::DeformedSphere(14);
  for (const Metric metric : {Metric::kGeodesic, Metric::kEuclidean}) {
    const Shape a = Preprocess(mesh, {.num_samples = 128, .metric = metric});
    const TriangleMesh moved =
        test::Transformed(mesh, test::SomeRotation(), Eigen::Vector3d(10, -3, 250), 3.7);
    const Shape b = Preprocess(moved, {.num_samples = 128, .metric = metric});
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.vertex_to_sample, b.vertex_to_sample);
    EXPECT_NEAR(b.area, 3.7 * 3.7 * a.area, 1e-9 * b.area);
    EXPECT_NEAR(b.max_distance, a.max_distance, 1e-5);
    ASSERT_EQ(a.distances.rows(), b.distances.rows());
    EXPECT_LT((a.distances - b.distances).cwiseAbs().maxCoeff(), 1e-5f);
    const Shape both[2] = {a, b};
    EXPECT_NEAR(CollectionSigma(both), 0.05 * a.max_distance, 1e-6);
  }
}

TEST(PreprocessShapeTest, SameResultWithOneOrTwoThreads) {
  const TriangleMesh mesh = test::DeformedSphere(10);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Shape one = Preprocess(mesh, {.num_samples = 64});
  omp_set_num_threads(2);
  const Shape two = Preprocess(mesh, {.num_samples = 64});
  omp_set_num_threads(before);
  EXPECT_EQ(one.samples, two.samples);
  EXPECT_EQ(one.vertex_to_sample, two.vertex_to_sample);
  EXPECT_EQ(one.distances, two.distances);
}

TEST(PreprocessShapeTest, EuclideanModeUsesStraightLines) {
  const TriangleMesh mesh = test::DeformedSphere(8);
  const Shape shape = Preprocess(mesh, {.num_samples = 50, .metric = Metric::kEuclidean});
  ExpectValidMatrix(shape);
  EXPECT_EQ(shape.metric, Metric::kEuclidean);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      const double d =
          (mesh.vertices.row(shape.samples[i]) - mesh.vertices.row(shape.samples[j]))
              .norm() /
          shape.scale;
      EXPECT_NEAR(shape.distances(i, j), d, 1e-6);
    }
  }
  // Cells: nearest sample in space.
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    double best = kInf;
    int best_i = -1;
    for (int i = 0; i < 50; ++i) {
      const double d =
          (mesh.vertices.row(v) - mesh.vertices.row(shape.samples[i])).norm();
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    EXPECT_EQ(shape.vertex_to_sample[v], best_i);
  }
}

// A large sphere, a small one far away, and an unreferenced vertex: samples only on the
// large one; the others take the sample of their nearest large-sphere vertex.
TEST(PreprocessShapeTest, SamplesTheMainComponentOnly) {
  const TriangleMesh big = test::GeodesicSphere(6, 0.1);
  const TriangleMesh small = test::Transformed(
      test::GeodesicSphere(3), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.3);
  TriangleMesh mesh = Concatenate(small, big, Eigen::RowVector3d(0, 0, 0));
  // Move the small sphere out to x = 3 and add an unreferenced vertex at (0, 0, -5).
  for (int v = 0; v < small.num_vertices(); ++v) mesh.vertices(v, 0) += 3.0;
  mesh.vertices.conservativeResize(mesh.num_vertices() + 1, 3);
  mesh.vertices.row(mesh.num_vertices() - 1) << 0.0, 0.0, -5.0;
  const int ns = small.num_vertices();
  const int nb = big.num_vertices();
  const Shape shape = Preprocess(mesh, {.num_samples = 8192});
  ExpectValidMatrix(shape);
  EXPECT_EQ(shape.num_samples(), nb);  // clamped to the main component
  for (int s : shape.samples) {
    EXPECT_GE(s, ns);
    EXPECT_LT(s, ns + nb);
  }
  EXPECT_NEAR(shape.area, SurfaceArea(big), 1e-9);
  for (int v : std::vector<int>{0, ns - 1, ns + nb}) {
    int nearest = ns;
    for (int u = ns; u < ns + nb; ++u) {
      if ((mesh.vertices.row(u) - mesh.vertices.row(v)).norm() <
          (mesh.vertices.row(nearest) - mesh.vertices.row(v)).norm()) {
        nearest = u;
      }
    }
    EXPECT_EQ(shape.vertex_to_sample[v], shape.vertex_to_sample[nearest]) << v;
  }
  // Every main vertex is its own sample (M = all of them).
  for (int i = 0; i < nb; ++i) {
    EXPECT_EQ(shape.samples[shape.vertex_to_sample[shape.samples[i]]], shape.samples[i]);
  }
}

TEST(PreprocessShapeTest, DegenerateFacesDoNotHurt) {
  TriangleMesh mesh = test::GeodesicSphere(6, 0.1);
  const int n = mesh.num_vertices();
  const Shape clean = Preprocess(mesh, {.num_samples = 30});
  // A repeated-vertex face, and a zero-area face on a vertex placed on an edge's
  // midpoint (a "T" on a new vertex).
  mesh.vertices.conservativeResize(n + 1, 3);
  mesh.vertices.row(n) =
      0.5 * (mesh.vertices.row(mesh.faces(0, 0)) + mesh.vertices.row(mesh.faces(0, 1)));
  mesh.faces.conservativeResize(mesh.num_faces() + 2, 3);
  mesh.faces.row(mesh.num_faces() - 2) << 3, 3, 5;
  mesh.faces.row(mesh.num_faces() - 1) << mesh.faces(0, 0), n, mesh.faces(0, 1);
  const Shape shape = Preprocess(mesh, {.num_samples = 30});
  ExpectValidMatrix(shape);
  EXPECT_TRUE(shape.distances.allFinite());
  EXPECT_NEAR(shape.area, clean.area, 1e-12);
}

TEST(PreprocessShapeTest, TinyMeshClampsSamples) {
  const TriangleMesh quad = test::FromLists({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                            {{0, 1, 2}, {0, 2, 3}});
  const Shape shape = Preprocess(quad, {.num_samples = 512});
  ExpectValidMatrix(shape);
  EXPECT_EQ(shape.num_samples(), 4);
  // The first sample is the vertex farthest from vertex 0: vertex 2, across the
  // diagonal; the unit square has area 1, so distances are plain lengths.
  EXPECT_EQ(shape.samples[0], 2);
  EXPECT_EQ(shape.samples[1], 0);
  EXPECT_NEAR(shape.max_distance, std::sqrt(2.0), 1e-6);
}

TEST(PreprocessShapeTest, RejectsUnusableMeshes) {
  const TriangleMesh no_faces = test::FromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {});
  EXPECT_EQ(PreprocessShape(no_faces, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  const TriangleMesh flat =
      test::FromLists({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}});
  EXPECT_EQ(PreprocessShape(flat, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  TriangleMesh bad_index =
      test::FromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}});
  EXPECT_EQ(PreprocessShape(bad_index, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  TriangleMesh nan = test::FromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  nan.vertices(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PreprocessShape(nan, {}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(PreprocessShape(test::GeodesicSphere(2), {.num_samples = 1}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(CollectionSigmaTest, FivePercentOfTheMeanMaximum) {
  EXPECT_EQ(CollectionSigma({}), 0.0);
  std::vector<Shape> shapes(3);
  shapes[0].max_distance = 1.0;
  shapes[1].max_distance = 2.0;
  shapes[2].max_distance = 4.5;
  EXPECT_DOUBLE_EQ(CollectionSigma(shapes), 0.05 * 7.5 / 3.0);
}

// A real scan (FAUST, remeshed to ~5k vertices): runs, and is pose-invariant.
TEST(PreprocessShapeTest, FaustShape) {
  const std::filesystem::path path =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k" / "tr_reg_000.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const TriangleMesh mesh = LoadMesh(path).value();
  const Shape a = Preprocess(mesh, {.num_samples = 64});
  ExpectValidMatrix(a);
  const Shape b = Preprocess(
      test::Transformed(mesh, test::SomeRotation(), Eigen::Vector3d(1, 2, 3), 0.01),
      {.num_samples = 64});
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_LT((a.distances - b.distances).cwiseAbs().maxCoeff(), 1e-5f);
  // A human body: the largest geodesic extent is about 1.3 x sqrt(area) or so
  // (height 1.7 m, area 1.8 m^2); check a loose range.
  EXPECT_GT(a.max_distance, 0.8);
  EXPECT_LT(a.max_distance, 2.5);
}

}  // namespace
}  // namespace cmaps
