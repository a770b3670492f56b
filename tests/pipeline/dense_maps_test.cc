// Dense vertex maps of a network, on three figures of the default collection whose
// network is built by hand from exact sample maps (base 0, pairs (0, 1) and (0, 2), so
// phi_12 goes through the base). The only error of the sample-level answer is snapping
// to the samples; the dense map must clearly beat it. Errors are measured here with the
// benchmark protocol (EvaluateVertexMap: geodesic fields from the images), independently
// of the evaluation's own dense row (fields from the ground truth).
#include "cmaps/pipeline/dense_maps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "cmaps/collection/default_collection.h"
#include "cmaps/eval/map_evaluation.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/shape/geodesic_distance.h"

namespace cmaps {
namespace {

constexpr int kShapes = 3;
constexpr int kSamples = 100;
constexpr int kEvaluationStride = 15;  // every 15th template point is evaluated: 300

// The product's options (export and evaluation use the defaults). Smaller ones (60
// eigenpairs, 500 ZoomOut points) saved ~2 s but raised the dense error by ~20% (0.034
// against 0.030), too close to the thresholds below.
DenseMapsOptions TestOptions() { return DenseMapsOptions{}; }

// Every stride-th template point of a ground truth (mirror map included).
ShapeGroundTruth Subsample(const ShapeGroundTruth& gt, int stride) {
  ShapeGroundTruth out;
  out.template_to_vertex_mirrored.emplace();
  for (int k = 0; k < gt.num_template_points(); k += stride) {
    out.template_to_vertex.push_back(gt.template_to_vertex[k]);
    out.template_to_vertex_mirrored->push_back((*gt.template_to_vertex_mirrored)[k]);
  }
  return out;
}

// The exact sample map i -> j: each sample takes the sample of the ground-truth vertex
// of its nearest template point (template points are 3x denser than vertices).
PointMap ExactSampleMap(const GeneratedCollection& g, const std::vector<Shape>& shapes,
                        int i, int j) {
  PointMap map(shapes[i].num_samples());
  for (int s = 0; s < shapes[i].num_samples(); ++s) {
    const Eigen::RowVector3d p = shapes[i].mesh.vertices.row(shapes[i].samples[s]);
    Eigen::Index k = 0;
    (g.template_positions[i].rowwise() - p).rowwise().squaredNorm().minCoeff(&k);
    map[s] = shapes[j].vertex_to_sample[g.ground_truth[j].template_to_vertex[k]];
  }
  return map;
}

class DenseMapsTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    DefaultCollectionOptions options;
    options.num_shapes = 8;  // the generator's minimum; only the first 3 are used
    options.min_vertices = 1200;
    options.max_vertices = 1600;
    options.num_template_points = 4500;
    absl::StatusOr<GeneratedCollection> generated = GenerateDefaultCollection(options);
    ASSERT_TRUE(generated.ok()) << generated.status();
    generated_ = new GeneratedCollection(*std::move(generated));
    collection_ = new BuiltCollection;
    PreprocessOptions preprocess;
    preprocess.num_samples = kSamples;
    for (int s = 0; s < kShapes; ++s) {
      absl::StatusOr<Shape> shape = PreprocessShape(generated_->meshes[s], preprocess);
      ASSERT_TRUE(shape.ok()) << shape.status();
      collection_->shapes.push_back(*std::move(shape));
      ground_truth_.push_back(Subsample(generated_->ground_truth[s], kEvaluationStride));
    }
    std::vector<SeedPair> seed;
    for (int j = 1; j < kShapes; ++j) {
      SeedPair pair;
      pair.base = 0;
      pair.shape = j;
      pair.in_tree = true;
      pair.align_weight = 1.0;
      pair.x = ExactSampleMap(*generated_, collection_->shapes, 0, j);
      pair.y = ExactSampleMap(*generated_, collection_->shapes, j, 0);
      pair.x_weights.assign(pair.x.size(), 1.0f);
      pair.y_weights.assign(pair.y.size(), 1.0f);
      seed.push_back(std::move(pair));
    }
    absl::StatusOr<Network> network =
        Network::Create({kSamples, kSamples, kSamples}, {0}, std::move(seed));
    ASSERT_TRUE(network.ok()) << network.status();
    collection_->maps.emplace();
    collection_->maps->bases = {0};
    collection_->maps->network = *std::move(network);
    NullProgress progress;
    const std::vector<int> all = {0, 1, 2};
    absl::StatusOr<CollectionDenseData> data =
        ComputeCollectionDenseData(*collection_, all, TestOptions(), progress);
    ASSERT_TRUE(data.ok()) << data.status();
    data_ = new CollectionDenseData(*std::move(data));
    // All pairs in parallel (ForEachGivesEveryPairInOrder checks some against single
    // DenseNetworkMap calls).
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < kShapes; ++i) {
      for (int j = 0; j < kShapes; ++j) pairs.emplace_back(i, j);
    }
    const absl::Status status =
        ForEachDenseNetworkMap(*collection_, *data_, pairs, TestOptions(), progress,
                               [&](int p, const std::vector<int>& map) {
                                 dense_[pairs[p].first][pairs[p].second] = map;
                                 return absl::OkStatus();
                               });
    ASSERT_TRUE(status.ok()) << status;
  }
  static void TearDownTestSuite() {
    delete data_;
    delete collection_;
    delete generated_;
  }

  // Mean benchmark error of a vertex map i -> j at the template points.
  static double MeanError(const std::vector<int>& map, int i, int j) {
    const Shape& target = collection_->shapes[j];
    const absl::StatusOr<GeodesicDistance> geodesics =
        GeodesicDistance::Create(target.mesh);
    EXPECT_TRUE(geodesics.ok());
    const absl::StatusOr<MapErrors> errors = EvaluateVertexMap(
        map, ground_truth_[i], ground_truth_[j], target.mesh.num_vertices(), target.scale,
        [&](int v) { return geodesics->DistancesFrom(std::span<const int>(&v, 1)); });
    EXPECT_TRUE(errors.ok()) << errors.status();
    double sum = 0.0;
    for (const double e : errors->errors) sum += e;
    return sum / errors->errors.size();
  }

  static GeneratedCollection* generated_;
  static BuiltCollection* collection_;
  static std::vector<ShapeGroundTruth> ground_truth_;
  static CollectionDenseData* data_;
  static std::vector<int> dense_[kShapes][kShapes];  // DenseNetworkMap(i, j)
};

GeneratedCollection* DenseMapsTest::generated_ = nullptr;
BuiltCollection* DenseMapsTest::collection_ = nullptr;
std::vector<ShapeGroundTruth> DenseMapsTest::ground_truth_;
CollectionDenseData* DenseMapsTest::data_ = nullptr;
std::vector<int> DenseMapsTest::dense_[kShapes][kShapes];

TEST_F(DenseMapsTest, DenseMapOfExactSampleMapBeatsTheSnappingFloor) {
  double dense_sum = 0.0, snapped_sum = 0.0;
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}}) {
    const Shape& source = collection_->shapes[i];
    const Shape& target = collection_->shapes[j];
    const absl::StatusOr<PointMap> phi = collection_->maps->network.MapSamples(i, j);
    ASSERT_TRUE(phi.ok());
    const absl::StatusOr<std::vector<int>> snapped =
        SampleMapToVertexMap(source.vertex_to_sample, *phi, target.samples);
    ASSERT_TRUE(snapped.ok());
    const double dense_error = MeanError(dense_[i][j], i, j);
    const double snapped_error = MeanError(*snapped, i, j);
    std::printf("%d -> %d: dense %.4f, nearest sample %.4f\n", i, j, dense_error,
                snapped_error);
    // Measured: dense 0.025-0.035, nearest sample 0.052-0.064 (M = 100, ~1.4k vertices).
    EXPECT_LT(dense_error, 0.8 * snapped_error);
    dense_sum += dense_error;
    snapped_sum += snapped_error;
  }
  EXPECT_LT(dense_sum, 0.65 * snapped_sum);  // measured 0.52
}

TEST_F(DenseMapsTest, EveryVertexGetsAnImageInRange) {
  for (int i = 0; i < kShapes; ++i) {
    for (int j = 0; j < kShapes; ++j) {
      const std::vector<int>* map = &dense_[i][j];
      ASSERT_EQ(static_cast<int>(map->size()),
                collection_->shapes[i].mesh.num_vertices());
      const int nt = collection_->shapes[j].mesh.num_vertices();
      EXPECT_TRUE(
          std::all_of(map->begin(), map->end(), [&](int t) { return t >= 0 && t < nt; }));
      if (i == j) {
        std::vector<int> identity(map->size());
        std::iota(identity.begin(), identity.end(), 0);
        EXPECT_EQ(*map, identity);
      }
    }
  }
}

TEST_F(DenseMapsTest, BadIndicesAndMissingInputsAreErrors) {
  EXPECT_EQ(DenseNetworkMap(*collection_, *data_, -1, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DenseNetworkMap(*collection_, *data_, 0, kShapes).status().code(),
            absl::StatusCode::kInvalidArgument);
  const CollectionDenseData none;
  EXPECT_EQ(DenseNetworkMap(*collection_, none, 0, 1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  BuiltCollection no_network;
  no_network.shapes = collection_->shapes;
  EXPECT_EQ(DenseNetworkMap(no_network, *data_, 0, 1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  NullProgress progress;
  const std::vector<int> bad = {0, 7};
  EXPECT_EQ(ComputeCollectionDenseData(*collection_, bad, DenseMapsOptions{}, progress)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(DenseMapsTest, ForEachGivesEveryPairInOrder) {
  const std::vector<std::pair<int, int>> pairs = {{2, 1}, {0, 0}, {1, 0}};
  EXPECT_EQ(ShapesOfPairs(pairs), (std::vector<int>{0, 1, 2}));
  // One single call against the parallel set-up (each costs ~0.2 s).
  const absl::StatusOr<std::vector<int>> single =
      DenseNetworkMap(*collection_, *data_, 2, 1, TestOptions().dense);
  ASSERT_TRUE(single.ok()) << single.status();
  EXPECT_EQ(*single, dense_[2][1]);
  NullProgress progress;
  std::vector<int> order;
  const absl::Status status = ForEachDenseNetworkMap(
      *collection_, *data_, pairs, TestOptions(), progress,
      [&](int p, const std::vector<int>& map) {
        order.push_back(p);
        EXPECT_EQ(map, dense_[pairs[p].first][pairs[p].second]) << p;
        return absl::OkStatus();
      });
  ASSERT_TRUE(status.ok()) << status;
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
  // An error of the consumer stops the work and comes back.
  int calls = 0;
  const absl::Status stopped =
      ForEachDenseNetworkMap(*collection_, *data_, pairs, TestOptions(), progress,
                             [&](int, const std::vector<int>&) {
                               ++calls;
                               return absl::DataLossError("disk full");
                             });
  EXPECT_EQ(stopped.code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(calls, 1);
}

// The former entry points (full spectra) give exactly the maps of the data.
TEST_F(DenseMapsTest, SpectraEntryPointsGiveTheMapsOfTheData) {
  NullProgress progress;
  const absl::StatusOr<CollectionSpectra> spectra = ComputeCollectionSpectra(
      *collection_, std::vector<int>{1, 2}, TestOptions(), progress);
  ASSERT_TRUE(spectra.ok()) << spectra.status();
  EXPECT_EQ(spectra->Find(0), nullptr);
  const absl::StatusOr<std::vector<int>> map =
      DenseNetworkMap(*collection_, *spectra, 2, 1, TestOptions().dense);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(*map, dense_[2][1]);
  EXPECT_EQ(DenseNetworkMap(*collection_, *spectra, 0, 1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  const absl::StatusOr<PointMap> phi = collection_->maps->network.MapSamples(1, 2);
  ASSERT_TRUE(phi.ok());
  const absl::StatusOr<std::vector<int>> vertex_map =
      DenseVertexMap(collection_->shapes[1], *spectra->Find(1), collection_->shapes[2],
                     *spectra->Find(2), *phi, TestOptions().dense);
  ASSERT_TRUE(vertex_map.ok()) << vertex_map.status();
  EXPECT_EQ(*vertex_map, dense_[1][2]);
}

class CancelAtOnce final : public ProgressSink {
 public:
  void BeginStage(std::string_view, int) override {}
  void Advance(int) override {}
  void Note(std::string_view) override {}
  bool Cancelled() const override { return true; }
};

TEST_F(DenseMapsTest, CancellationStopsBothStages) {
  CancelAtOnce cancel;
  const std::vector<int> shapes = {0};
  EXPECT_EQ(ComputeCollectionDenseData(*collection_, shapes, DenseMapsOptions{}, cancel)
                .status()
                .code(),
            absl::StatusCode::kCancelled);
  const std::vector<std::pair<int, int>> pairs = {{0, 1}};
  EXPECT_EQ(ForEachDenseNetworkMap(
                *collection_, *data_, pairs, DenseMapsOptions{}, cancel,
                [](int, const std::vector<int>&) { return absl::OkStatus(); })
                .code(),
            absl::StatusCode::kCancelled);
}

// A source with vertices off its main component (a far-away triangle and an
// unreferenced vertex): they take the image of their nearest sample.
TEST_F(DenseMapsTest, VerticesOffTheMainComponentTakeTheirSamplesImage) {
  TriangleMesh mesh = generated_->meshes[1];
  const int nv = mesh.num_vertices();
  mesh.vertices.conservativeResize(nv + 4, 3);
  const Eigen::RowVector3d far = mesh.vertices.colwise().maxCoeff().array() + 1.0;
  mesh.vertices.row(nv) = far;
  mesh.vertices.row(nv + 1) = far + Eigen::RowVector3d(0.01, 0, 0);
  mesh.vertices.row(nv + 2) = far + Eigen::RowVector3d(0, 0.01, 0);
  mesh.vertices.row(nv + 3) = -far;  // referenced by no face
  mesh.faces.conservativeResize(mesh.num_faces() + 1, 3);
  mesh.faces.row(mesh.num_faces() - 1) << nv, nv + 1, nv + 2;
  PreprocessOptions preprocess;
  preprocess.num_samples = kSamples;
  const absl::StatusOr<Shape> source = PreprocessShape(mesh, preprocess);
  ASSERT_TRUE(source.ok()) << source.status();
  const absl::StatusOr<DenseShapeData> source_data = ComputeDenseShapeData(
      *source, TestOptions().spectrum, TestOptions().dense.zoomout.final_size);
  ASSERT_TRUE(source_data.ok()) << source_data.status();
  const Shape& target = collection_->shapes[2];
  // Exact map from the modified shape: its first nv vertices are those of shape 1.
  PointMap map(source->num_samples());
  for (int s = 0; s < source->num_samples(); ++s) {
    const Eigen::RowVector3d p = source->mesh.vertices.row(source->samples[s]);
    Eigen::Index k = 0;
    (generated_->template_positions[1].rowwise() - p)
        .rowwise()
        .squaredNorm()
        .minCoeff(&k);
    map[s] = target.vertex_to_sample[generated_->ground_truth[2].template_to_vertex[k]];
  }
  map[source->vertex_to_sample[nv + 3]] = kUnmapped;  // then the sample's dense image
  const absl::StatusOr<std::vector<int>> dense = DenseVertexMap(
      *source, *source_data, target, *data_->Find(2), map, TestOptions().dense);
  ASSERT_TRUE(dense.ok()) << dense.status();
  ASSERT_EQ(static_cast<int>(dense->size()), nv + 4);
  const int unmapped_sample = source->vertex_to_sample[nv + 3];
  for (int v = nv; v < nv + 4; ++v) {
    const int s = source->vertex_to_sample[v];
    const int expected =
        s == unmapped_sample ? (*dense)[source->samples[s]] : target.samples[map[s]];
    EXPECT_EQ((*dense)[v], expected) << "vertex " << v;
  }
}

TEST_F(DenseMapsTest, EvaluationDenseRowMatchesTheProtocol) {
  CollectionEvaluationOptions options;
  options.dense_vertex_maps = true;
  options.dense = TestOptions();
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(*collection_, ground_truth_, options);
  ASSERT_TRUE(accuracy.ok()) << accuracy.status();
  const absl::StatusOr<CollectionAccuracy> plain =
      EvaluateCollection(*collection_, ground_truth_);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->consistent_dense.num_pairs, 0);
  EXPECT_EQ(accuracy->consistent.plain.mean, plain->consistent.plain.mean);
  ASSERT_EQ(accuracy->consistent_dense.num_pairs, kShapes * (kShapes - 1));
  double expected = 0.0;
  for (int i = 0; i < kShapes; ++i) {
    for (int j = 0; j < kShapes; ++j) {
      if (i != j) expected += MeanError(dense_[i][j], i, j);
    }
  }
  expected /= kShapes * (kShapes - 1);
  std::printf("dense mean from the images' fields %.5f\n", expected);
  std::printf("%s", accuracy->Report(collection_->shapes).c_str());
  // Fields from the ground truth instead of the images: fast marching is symmetric up
  // to its discretisation.
  EXPECT_NEAR(accuracy->consistent_dense.plain.mean, expected, 0.02 * expected);
  // Measured 0.030 against 0.057.
  EXPECT_LT(accuracy->consistent_dense.plain.mean,
            0.65 * accuracy->consistent.plain.mean);
  EXPECT_GT(accuracy->consistent_dense.symmetric.count, 0);
  EXPECT_LE(accuracy->consistent_dense.symmetric.mean,
            accuracy->consistent_dense.plain.mean);
}

// The initial maps' dense row: same pairs as M_init, the same method as for phi_ij, and
// (exact maps) below their snapped error; a pair M_init lacks is NotFound.
TEST_F(DenseMapsTest, InitialMapsGetTheirOwnDenseRow) {
  BuiltCollection collection = *collection_;
  ModelGraph initial(kShapes);
  const std::vector<int> samples(kShapes, kSamples);
  for (const auto& [i, j] : {std::pair{1, 2}, std::pair{2, 1}}) {
    InitialMap map;
    map.source = i;
    map.target = j;
    map.map = ExactSampleMap(*generated_, collection.shapes, i, j);
    ASSERT_TRUE(initial.AddMap(std::move(map), samples).ok());
  }
  collection.initial = std::move(initial);
  CollectionEvaluationOptions options;
  options.dense_vertex_maps = true;
  options.dense = TestOptions();
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(collection, ground_truth_, options);
  ASSERT_TRUE(accuracy.ok()) << accuracy.status();
  EXPECT_EQ(accuracy->initial.num_pairs, 2);
  EXPECT_EQ(accuracy->initial_dense.num_pairs, 2);
  EXPECT_LT(accuracy->initial_dense.plain.mean, 0.8 * accuracy->initial.plain.mean);

  NullProgress progress;
  const absl::StatusOr<CollectionDenseData> data = ComputeCollectionDenseData(
      collection, std::vector<int>{0, 1, 2}, TestOptions(), progress);
  ASSERT_TRUE(data.ok());
  EXPECT_EQ(DenseInitialMap(collection, *data, 0, 1).status().code(),
            absl::StatusCode::kNotFound);
  const absl::StatusOr<std::vector<int>> dense = DenseInitialMap(collection, *data, 1, 2);
  ASSERT_TRUE(dense.ok()) << dense.status();
  EXPECT_EQ(static_cast<int>(dense->size()), collection.shapes[1].mesh.num_vertices());
  BuiltCollection without = *collection_;
  EXPECT_EQ(DenseInitialMap(without, *data, 1, 2).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace cmaps
