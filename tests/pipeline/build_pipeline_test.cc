// End-to-end tests of the build job on a small collection made in the test: copies of
// one asymmetric blob, each mildly stretched and with its vertices shuffled, so the
// ground truth is known (vertex v of the blob is vertex perm_k[v] of shape k).
#include "cmaps/pipeline/build_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>

#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/off_writer.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/dense_data_codec.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "testing/meshes.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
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
    TriangleMesh mesh = test::OctahedronSphere(3, "blob");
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

TEST(BuildPipelineTest, ExactInitialMapsGiveTheGroundTruthUpToNearbySamples) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_exact";
  const TestCollection c = MakeCollection(dir);
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      Build(c, WriteInitialMaps(c, 0.0, dir / "maps.csv"), &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  ASSERT_TRUE(built->maps.has_value());
  EXPECT_EQ(summary.completed_stage, "spectra");  // the dense-map data, last
  EXPECT_EQ(summary.initial_maps, kShapes * (kShapes - 1));
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(*built, c.ground_truth);
  ASSERT_TRUE(accuracy.ok()) << accuracy.status();
  // The exact maps' only error is snapping to the 64 samples (spacing ~0.13 here); the
  // network's images are those samples or their immediate neighbours.
  EXPECT_EQ(accuracy->consistent.num_pairs, kShapes * (kShapes - 1));
  EXPECT_GE(accuracy->consistent.plain.fraction_under_025, 0.99);
  EXPECT_LE(accuracy->consistent.plain.mean, accuracy->initial.plain.mean * 1.25);
  // The ground truth on the samples: sample s of S_i (vertex v) goes to the sample of
  // S_j whose cell holds v's true vertex. The snapped input holds it for 96% of the
  // samples (the rest a next-door sample); the network, which composes two snapped maps
  // through a base and whose joint optimisation trades single images for neighbourhood
  // preservation, gives it exactly for about 72% (78% on the maps of the base itself,
  // measured), and every other image is a nearby sample: within 3 times the largest
  // distance of a sample of S_j to its nearest other sample.
  const Network& network = built->maps->network;
  const std::vector<int>& bases = built->maps->bases;
  int exact = 0, total = 0, base_exact = 0, base_total = 0;
  double worst = 0.0;  // in sample spacings
  for (int i = 0; i < kShapes; ++i) {
    const Shape& si = built->shapes[i];
    std::vector<int> blob_of(c.perm[i].size());  // blob vertex of each vertex of S_i
    for (size_t v = 0; v < c.perm[i].size(); ++v) blob_of[c.perm[i][v]] = v;
    for (int j = 0; j < kShapes; ++j) {
      if (i == j) continue;
      const Shape& sj = built->shapes[j];
      double spacing = 0.0;
      for (int t = 0; t < sj.num_samples(); ++t) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int u = 0; u < sj.num_samples(); ++u) {
          if (u != t) nearest = std::min<double>(nearest, sj.distances(t, u));
        }
        spacing = std::max(spacing, nearest);
      }
      const bool from_base = std::count(bases.begin(), bases.end(), i) > 0;
      const absl::StatusOr<PointMap> phi = network.MapSamples(i, j);
      ASSERT_TRUE(phi.ok()) << phi.status();
      for (int s = 0; s < si.num_samples(); ++s) {
        const int truth = sj.vertex_to_sample[c.perm[j][blob_of[si.samples[s]]]];
        ASSERT_NE((*phi)[s], kUnmapped);
        const bool right = (*phi)[s] == truth;
        exact += right;
        ++total;
        base_exact += from_base && right;
        base_total += from_base;
        worst = std::max<double>(worst, sj.distances((*phi)[s], truth) / spacing);
      }
    }
  }
  std::cout << exact << " of " << total << " sample images are the ground truth ("
            << base_exact << " of " << base_total << " from a base), the others within "
            << worst << " sample spacings\n";
  EXPECT_GE(exact, 0.68 * total);
  EXPECT_GE(base_exact, 0.72 * base_total);
  EXPECT_LE(worst, 3.0);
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

  // The sample rows over the maps into 2 sampled targets: every source of each.
  const int n = static_cast<int>(built->shapes.size());
  const int64_t points = accuracy->consistent.plain.count / (n * (n - 1));
  CollectionEvaluationOptions two;
  two.max_targets = 2;
  const absl::StatusOr<CollectionAccuracy> sampled =
      EvaluateCollection(*built, c.ground_truth, two);
  ASSERT_TRUE(sampled.ok()) << sampled.status();
  EXPECT_EQ(sampled->consistent.num_pairs, 2 * (n - 1));
  EXPECT_EQ(sampled->consistent.plain.count, 2 * (n - 1) * points);
  EXPECT_NE(sampled->consistent.plain.mean, accuracy->consistent.plain.mean);
  two.max_targets = n;  // as many as there are: every target
  EXPECT_EQ(EvaluateCollection(*built, c.ground_truth, two)->consistent.plain.mean,
            accuracy->consistent.plain.mean);
  two.max_targets = -1;
  EXPECT_FALSE(EvaluateCollection(*built, c.ground_truth, two).ok());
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

void ExpectSameData(const CollectionDenseData& a, const CollectionDenseData& b) {
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (size_t s = 0; s < a.shapes.size(); ++s) {
    ASSERT_EQ(a.shapes[s].has_value(), b.shapes[s].has_value()) << s;
    if (!a.shapes[s]) continue;
    EXPECT_EQ(a.shapes[s]->basis, b.shapes[s]->basis) << s;  // bit for bit
    EXPECT_EQ(a.shapes[s]->points, b.shapes[s]->points) << s;
    EXPECT_EQ(a.shapes[s]->sample_local, b.shapes[s]->sample_local) << s;
    EXPECT_EQ(a.shapes[s]->component_vertices, b.shapes[s]->component_vertices) << s;
  }
}

// The build keeps the dense-map data (from the matcher's spectra), the snapshot gives
// them back, and dense maps from them are those of freshly computed spectra.
TEST(BuildPipelineTest, DenseDataAreKeptAndGiveTheMapsOfFreshSpectra) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_dense_data";
  const TestCollection c = MakeCollection(dir);
  const std::vector<fs::path> files(c.files.begin(), c.files.begin() + 3);
  BuildOptions options;
  options.preprocess.num_samples = 64;  // the matcher makes M_init
  NullProgress progress;
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      BuildCollection(files, options, progress, &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  EXPECT_EQ(summary.completed_stage, "spectra");
  ASSERT_TRUE(built->dense_data.has_value());
  ASSERT_EQ(built->dense_data->shapes.size(), 3u);

  const absl::StatusOr<SnapshotFile> file =
      SnapshotFile::Parse(ToSnapshot(*built).Serialize());
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_NE(file->FindSection(kDenseDataSectionTag), nullptr);
  const absl::StatusOr<BuiltCollection> loaded = FromSnapshot(*file);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_TRUE(loaded->dense_data.has_value());
  ExpectSameData(*loaded->dense_data, *built->dense_data);

  // Fresh: every eigensolve again, from the loaded shapes.
  const absl::StatusOr<CollectionDenseData> fresh = ComputeCollectionDenseData(
      *loaded, std::vector<int>{0, 1, 2}, DenseMapsOptions{}, progress);
  ASSERT_TRUE(fresh.ok()) << fresh.status();
  ExpectSameData(*fresh, *loaded->dense_data);
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{2, 0}, std::pair{1, 2}}) {
    const absl::StatusOr<std::vector<int>> stored = DenseNetworkMap(*loaded, i, j);
    const absl::StatusOr<std::vector<int>> computed =
        DenseNetworkMap(*loaded, *fresh, i, j);
    ASSERT_TRUE(stored.ok()) << stored.status();
    ASSERT_TRUE(computed.ok()) << computed.status();
    EXPECT_EQ(*stored, *computed) << i << " -> " << j;
    EXPECT_EQ(static_cast<int>(stored->size()), loaded->shapes[i].mesh.num_vertices());
    // The dense map follows the network: most vertices land within 2 sigma of their
    // true image (exact would be perm[j][blob vertex]).
    int close = 0;
    const Shape& target = loaded->shapes[j];
    for (size_t v = 0; v < stored->size(); ++v) {
      int blob = 0;
      while (c.perm[i][blob] != static_cast<int>(v)) ++blob;
      const int truth = c.perm[j][blob];
      close += (target.mesh.vertices.row((*stored)[v]) - target.mesh.vertices.row(truth))
                   .norm() < 2.0 * loaded->sigma * target.scale;
    }
    EXPECT_GE(close, 0.8 * stored->size()) << i << " -> " << j;
  }
}

// A snapshot written without the data (older, or built with dense_data off): dense
// maps fail with FailedPrecondition until AddDenseData computes them.
TEST(BuildPipelineTest, SnapshotsWithoutDenseDataNeedThemComputed) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_no_dense_data";
  const TestCollection c = MakeCollection(dir);
  BuildOptions options;
  options.preprocess.num_samples = 64;
  options.initial_maps_csv = WriteInitialMaps(c, 0.1, dir / "maps.csv");
  options.dense_data = false;
  NullProgress progress;
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built =
      BuildCollection(c.files, options, progress, &summary);
  ASSERT_TRUE(built.ok()) << built.status();
  EXPECT_FALSE(built->dense_data.has_value());
  EXPECT_EQ(summary.completed_stage, "index");
  const SnapshotFile file = ToSnapshot(*built);
  EXPECT_EQ(file.FindSection(kDenseDataSectionTag), nullptr);
  absl::StatusOr<BuiltCollection> loaded = FromSnapshot(file);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_FALSE(loaded->dense_data.has_value());
  EXPECT_EQ(DenseNetworkMap(*loaded, 0, 1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(DenseNetworkMap(*loaded, 1, 1).ok());  // the identity needs none
  EXPECT_EQ(DenseNetworkMap(*loaded, 0, kShapes).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(AddDenseData(*loaded, DenseMapsOptions{}, progress).ok());
  ASSERT_TRUE(loaded->dense_data.has_value());
  EXPECT_TRUE(DenseNetworkMap(*loaded, 0, 1).ok());

  // Built from a CSV with the data on: the "spectra" stage computes them, the same.
  options.dense_data = true;
  const absl::StatusOr<BuiltCollection> with =
      BuildCollection(c.files, options, progress, &summary);
  ASSERT_TRUE(with.ok()) << with.status();
  ASSERT_TRUE(with->dense_data.has_value());
  ExpectSameData(*with->dense_data, *loaded->dense_data);
}

TEST(BuildPipelineTest, BadInitialMapsFailNamingTheLine) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_bad_csv";
  const TestCollection c = MakeCollection(dir);
  const fs::path csv = dir / "bad.csv";
  // The bad row is line 4 (the header is line 1); its fields hold no 4.
  std::ofstream(csv) << "source_shape,target_shape,source_vertex,target_vertex\n"
                     << "shape0,shape1,0,1\nshape1,shape2,3,3\nshape0,nosuch,0,1\n"
                     << "shape2,shape3,1,2\n";
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> built = Build(c, csv, &summary);
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string message(built.status().message());
  EXPECT_THAT(message, ::testing::ContainsRegex("(^|[^0-9])line 4: "));
  EXPECT_THAT(message, ::testing::HasSubstr("nosuch"));
  EXPECT_THAT(message, ::testing::HasSubstr("bad.csv"));
  EXPECT_THAT(message, ::testing::Not(::testing::HasSubstr("line 3")));
  EXPECT_THAT(message, ::testing::Not(::testing::HasSubstr("line 5")));
}

// A shape gets at most one sample per vertex of its main component: each shape that
// got fewer than asked is named in a note (the stages after preprocessing need not run:
// the initial maps here are refused).
TEST(BuildPipelineTest, SamplesAboveAShapesVertexCountAreNotedPerShape) {
  const fs::path dir = fs::path(testing::TempDir()) / "pipeline_lowered_samples";
  const TestCollection c = MakeCollection(dir);
  const int vertices = static_cast<int>(c.perm[0].size());
  const fs::path csv = dir / "empty.csv";
  std::ofstream(csv) << "";
  BuildOptions options;
  options.preprocess.num_samples = vertices + 50;
  options.preprocess.metric = Metric::kEuclidean;
  options.initial_maps_csv = csv;
  NullProgress progress;
  BuildSummary summary;
  ASSERT_FALSE(BuildCollection(c.files, options, progress, &summary).ok());
  EXPECT_EQ(summary.num_samples, vertices);
  ASSERT_EQ(summary.input_notes.size(), c.names.size());
  for (size_t k = 0; k < c.names.size(); ++k) {
    EXPECT_EQ(summary.input_notes[k],
              absl::StrCat(c.names[k], ": M = ", vertices, " samples, fewer than the ",
                           vertices + 50,
                           " asked for (at most one per vertex of its main component)"));
  }
  // Asked for no more than every shape has: no note.
  options.preprocess.num_samples = vertices;
  BuildSummary exact;
  ASSERT_FALSE(BuildCollection(c.files, options, progress, &exact).ok());
  EXPECT_TRUE(exact.input_notes.empty());
}

TEST(BuildPipelineTest, FullReportHoldsTheNestedReports) {
  BuildSummary summary;
  summary.num_shapes = 3;
  summary.skipped.push_back({"bad.off", "the file is empty"});
  summary.input_notes.push_back("a.off: 2 degenerate faces removed");
  summary.initial_maps = 6;
  summary.initial_maps_source = "matcher";
  summary.matcher.num_maps = 6;
  BaseIteration kept, dropped;
  kept.base = 2;
  kept.diffusion.base = 2;
  kept.diffusion.num_threads = 2;
  dropped.base = 0;
  summary.maps.iterations = {kept, dropped};
  summary.maps.kept_iterations = 1;
  summary.maps.stop_reason = "max_bases";
  const std::string report = summary.FullReport();
  EXPECT_THAT(report, StartsWith(summary.BriefReport()));
  EXPECT_THAT(report, HasSubstr("skipped bad.off: the file is empty"));
  EXPECT_THAT(report, HasSubstr("note: a.off: 2 degenerate faces removed"));
  EXPECT_THAT(report,
              HasSubstr("6 initial maps from matcher; " + summary.matcher.BriefReport()));
  EXPECT_THAT(report, HasSubstr(summary.maps.FullReport()));
  const std::string maps = summary.maps.FullReport();
  EXPECT_THAT(maps, StartsWith(summary.maps.BriefReport()));
  EXPECT_THAT(maps, HasSubstr("base 1 (shape 2, kept)"));
  EXPECT_THAT(maps, HasSubstr("base 2 (shape 0, dropped)"));
  EXPECT_THAT(maps, HasSubstr(kept.diffusion.BriefReport()));
  EXPECT_THAT(maps, HasSubstr("2 threads"));
  EXPECT_THAT(maps, HasSubstr(kept.joint.BriefReport()));
  EXPECT_THAT(maps, HasSubstr(kept.network.BriefReport()));
  EXPECT_THAT(maps, HasSubstr(kept.quality.BriefReport()));
}

}  // namespace
}  // namespace cmaps
