// End-to-end tests of the build job on a small collection made in the test: copies of
// one asymmetric blob, each mildly stretched and with its vertices shuffled, so the
// ground truth is known (vertex v of the blob is vertex perm_k[v] of shape k).
#include "cmaps/pipeline/build_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/off_writer.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "test_meshes.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
constexpr int kShapes = 5;

struct TestCollection {
  std::vector<fs::path> files;
  std::vector<std::vector<int>> perm;  // perm[k][v]: vertex of shape k for blob vertex v
  std::vector<ShapeGroundTruth> ground_truth;
  std::vector<std::string> names;
};

TestCollection MakeCollection(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const TriangleMesh blob = [] {
    TriangleMesh mesh = testing_meshes::Sphere(3, "blob");
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      Eigen::RowVector3d p = mesh.vertices.row(v);
      // A bump and a skew so that the blob has no intrinsic symmetry.
      const double bump =
          0.6 * std::exp(-8.0 * (p - Eigen::RowVector3d(0.6, 0.5, 0.6)).squaredNorm());
      p *= 1.0 + bump + 0.25 * std::max(0.0, p.z());
      p.x() *= 1.6;
      mesh.vertices.row(v) = p;
    }
    return mesh;
  }();
  TestCollection c;
  std::mt19937_64 random(7);
  for (int k = 0; k < kShapes; ++k) {
    const int nv = blob.num_vertices();
    std::vector<int> order(nv);  // order[new id] = blob id
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), random);
    std::vector<int> perm(nv);
    for (int id = 0; id < nv; ++id) perm[order[id]] = id;
    TriangleMesh mesh;
    mesh.name = "shape" + std::to_string(k);
    mesh.vertices.resize(nv, 3);
    const Eigen::RowVector3d stretch(1.0 + 0.04 * k, 1.0 - 0.03 * k,
                                     1.0 + 0.02 * (k % 2));
    for (int id = 0; id < nv; ++id) {
      mesh.vertices.row(id) = blob.vertices.row(order[id]).cwiseProduct(stretch);
    }
    mesh.faces = blob.faces;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      for (int a = 0; a < 3; ++a) mesh.faces(f, a) = perm[blob.faces(f, a)];
    }
    c.files.push_back(dir / (mesh.name + ".off"));
    EXPECT_TRUE(WriteOff(mesh, c.files.back()).ok());
    c.ground_truth.push_back({perm, std::nullopt});
    c.perm.push_back(perm);
    c.names.push_back(mesh.name);
  }
  return c;
}

// All ordered pairs; a fraction `wrong` of each map's rows points at a random vertex.
fs::path WriteInitialMaps(const TestCollection& c, double wrong, const fs::path& path) {
  std::mt19937_64 random(11);
  std::vector<VertexMap> maps;
  const int nv = static_cast<int>(c.perm[0].size());
  std::uniform_int_distribution<int> any_vertex(0, nv - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < kShapes; ++i) {
    for (int j = 0; j < kShapes; ++j) {
      if (i == j) continue;
      VertexMap map{i, j, 1.0, {}, {}};
      for (int v = 0; v < nv; ++v) {
        map.source_vertices.push_back(c.perm[i][v]);
        map.target_vertices.push_back(unit(random) < wrong ? any_vertex(random)
                                                           : c.perm[j][v]);
      }
      maps.push_back(std::move(map));
    }
  }
  EXPECT_TRUE(WriteInitialMapsCsv(maps, c.names, path).ok());
  return path;
}

absl::StatusOr<BuiltCollection> Build(const TestCollection& c, const fs::path& csv,
                                      BuildSummary* summary) {
  BuildOptions options;
  options.preprocess.num_samples = 64;
  options.initial_maps_csv = csv;
  NullProgress progress;
  return BuildCollection(c.files, options, progress, summary);
}

TEST(BuildPipelineTest, ExactInitialMapsGiveTheGroundTruth) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_exact";
  const TestCollection c = MakeCollection(dir);
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      Build(c, WriteInitialMaps(c, 0.0, dir / "maps.csv"), &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  ASSERT_TRUE(built->maps.has_value());
  EXPECT_EQ(summary.completed_stage, "index");
  EXPECT_EQ(summary.initial_maps, kShapes * (kShapes - 1));
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(*built, c.ground_truth);
  ASSERT_TRUE(accuracy.ok()) << accuracy.status();
  // The exact maps' only error is snapping to the 64 samples (spacing ~0.13 here); the
  // network's images are those samples or their immediate neighbours.
  EXPECT_EQ(accuracy->consistent.num_pairs, kShapes * (kShapes - 1));
  EXPECT_GE(accuracy->consistent.plain.fraction_under_025, 0.99);
  EXPECT_LE(accuracy->consistent.plain.mean, accuracy->initial.plain.mean * 1.25);
}

TEST(BuildPipelineTest, CorruptedInitialMapsAreImproved) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_corrupted";
  const TestCollection c = MakeCollection(dir);
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      Build(c, WriteInitialMaps(c, 0.3, dir / "maps.csv"), &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(*built, c.ground_truth);
  ASSERT_TRUE(accuracy.ok()) << accuracy.status();
  // The floor: exact initial maps, whose only error is snapping to the 64 samples.
  const absl::StatusOr<BuiltCollection> exact =
      Build(c, WriteInitialMaps(c, 0.0, dir / "exact.csv"), &summary);
  ASSERT_TRUE(exact.ok()) << exact.status();
  const double floor = EvaluateCollection(*exact, c.ground_truth)->initial.plain.mean;
  std::cout << accuracy->Report(built->shapes) << "snapping floor " << floor << "\n";
  // 30% of the input rows are wrong (about 12% of all points land farther than 0.25);
  // the consistent maps remove most of the error above the floor.
  EXPECT_LE(accuracy->initial.plain.fraction_under_025, 0.92);
  EXPECT_GE(accuracy->consistent.plain.fraction_under_025, 0.98);
  EXPECT_LT(accuracy->consistent.plain.mean - floor,
            0.4 * (accuracy->initial.plain.mean - floor));
}

TEST(BuildPipelineTest, SnapshotRoundTripAnswersTheSameQueries) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_snapshot";
  const TestCollection c = MakeCollection(dir);
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      Build(c, WriteInitialMaps(c, 0.1, dir / "maps.csv"), &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  const absl::StatusOr<SnapshotFile> file =
      SnapshotFile::Parse(ToSnapshot(*built).Serialize());
  ASSERT_TRUE(file.ok()) << file.status();
  const absl::StatusOr<BuiltCollection> loaded = FromSnapshot(*file);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_TRUE(loaded->maps.has_value());
  ASSERT_TRUE(loaded->initial.has_value());
  EXPECT_EQ(loaded->initial->maps().size(), built->initial->maps().size());
  EXPECT_EQ(loaded->maps->bases, built->maps->bases);
  for (int i = 0; i < kShapes; ++i) {
    for (int j = 0; j < kShapes; ++j) {
      EXPECT_EQ(*loaded->maps->network.MapSamples(i, j),
                *built->maps->network.MapSamples(i, j));
    }
  }
}

TEST(BuildPipelineTest, BadInitialMapsFailNamingTheLine) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_bad_csv";
  const TestCollection c = MakeCollection(dir);
  const fs::path csv = dir / "bad.csv";
  std::ofstream(csv) << "source_shape,target_shape,source_vertex,target_vertex\n"
                     << "shape0,shape1,0,1\nshape0,nosuch,0,1\n";
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built = Build(c, csv, &summary);
  ASSERT_FALSE(built.ok());
  EXPECT_THAT(built.status().message(), ::testing::HasSubstr("3"));
  EXPECT_THAT(built.status().message(), ::testing::HasSubstr("nosuch"));
}

}  // namespace
}  // namespace cmaps
