// The cmaps.v1 services against a real server on loopback: every answer is compared
// with the library's own computation on the snapshot the server wrote.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include "cmaps/network/cycle_errors.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/store/snapshot_file.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "point_lookup.h"
#include "server_fixture.h"

namespace cmaps::testing_server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("server_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    collection_ = new TestCollection(MakeTestCollection(*root_ / "shapes"));
    server::ServerOptions options;
    options.limits.max_lookup_points = 5000;
    server_ = StartServer(*root_ / "data", options).release();
    ASSERT_NE(server_, nullptr);
    stubs_ = new Stubs("127.0.0.1:" + std::to_string(server_->port()));
    const BuildResult build = BuildOverRpc(*stubs_, "demo", collection_->files);
    ASSERT_TRUE(build.upload.ok()) << build.upload.error_message();
    ASSERT_EQ(build.final.state(), v1::JOB_STATE_SUCCEEDED)
        << build.final.error().message();
    // The library's view of what the server serves: the snapshot it wrote.
    const absl::StatusOr<SnapshotFile> file =
        SnapshotFile::Read(*root_ / "data/collections/demo/v00000001.cmaps");
    ASSERT_TRUE(file.ok()) << file.status();
    absl::StatusOr<BuiltCollection> built = FromSnapshot(*file);
    ASSERT_TRUE(built.ok()) << built.status();
    built_ = new BuiltCollection(*std::move(built));
  }
  static void TearDownTestSuite() {
    delete stubs_;
    delete server_;
    delete built_;
    delete collection_;
    fs::remove_all(*root_);
    delete root_;
  }

  static const Shape& shape(int i) { return built_->shapes[i]; }
  static v1::GetMapRequest MapRequest(int i, int j, v1::MapLevel level,
                                      uint64_t version = 0) {
    v1::GetMapRequest request;
    *request.mutable_ref() = Ref("demo", version);
    request.set_source(shape(i).name);
    request.set_target(shape(j).name);
    request.set_level(level);
    return request;
  }
  static std::vector<int> DenseMap(int i, int j) {
    const std::vector<int> shapes = {i, j};
    absl::StatusOr<CollectionSpectra> spectra =
        ComputeCollectionSpectra(*built_, shapes, DenseMapsOptions{}, null_progress_);
    EXPECT_TRUE(spectra.ok()) << spectra.status();
    absl::StatusOr<std::vector<int>> map = DenseNetworkMap(*built_, *spectra, i, j);
    EXPECT_TRUE(map.ok()) << map.status();
    return *map;
  }

  struct CycleErrors {
    grpc::Status status;
    std::vector<v1::CycleError> cycles;
    int chunks = 0;
    size_t largest_chunk_bytes = 0;
  };
  static CycleErrors ReadCycleErrors(Stubs& stubs, const std::string& shape_name) {
    v1::StreamCycleErrorsRequest request;
    *request.mutable_ref() = Ref("demo");
    request.set_shape(shape_name);
    auto context = Context();
    auto reader = stubs.maps->StreamCycleErrors(context.get(), request);
    CycleErrors read;
    v1::CycleErrorChunk chunk;
    while (reader->Read(&chunk)) {
      read.cycles.insert(read.cycles.end(), chunk.cycles().begin(), chunk.cycles().end());
      read.largest_chunk_bytes = std::max(read.largest_chunk_bytes, chunk.ByteSizeLong());
      ++read.chunks;
    }
    read.status = reader->Finish();
    return read;
  }
  // `points` vertices of shape 0 (k % vertices for k = 0, 1, ...) looked up on shape 1.
  static v1::LookupPointsRequest LookupRequest(int points, uint64_t id) {
    v1::LookupPointsRequest request;
    *request.mutable_ref() = Ref("demo");
    request.set_request_id(id);
    request.set_source(shape(0).name);
    request.set_target(shape(1).name);
    for (int k = 0; k < points; ++k)
      request.add_vertices(k % shape(0).mesh.num_vertices());
    return request;
  }

  static inline fs::path* root_ = nullptr;
  static inline TestCollection* collection_ = nullptr;
  static inline server::CmapsServer* server_ = nullptr;
  static inline Stubs* stubs_ = nullptr;
  static inline BuiltCollection* built_ = nullptr;
  static inline NullProgress null_progress_;
};

TEST_F(ServerTest, HealthIsServingOverallAndPerService) {
  auto health = grpc::health::v1::Health::NewStub(stubs_->channel);
  for (const std::string name :
       {"", "cmaps.v1.Collections", "cmaps.v1.Maps", "cmaps.v1.Transfer"}) {
    grpc::ClientContext c;
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(name);
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&c, request, &response).ok()) << name;
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << name;
  }
}

TEST_F(ServerTest, BuildJobReportsStagesAndASummary) {
  const BuildResult build = BuildOverRpc(*stubs_, "stages", collection_->files);
  ASSERT_TRUE(build.upload.ok());
  EXPECT_EQ(build.final.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(build.final.version(), 1u);
  EXPECT_THAT(build.final.summary_json(), HasSubstr("\"shapes\": 6"));
  // A watcher sees the newest state at each write (coalesced, never queued): at least
  // the state when it subscribed and the end.
  EXPECT_GE(build.events.size(), 2u);
  EXPECT_FALSE(build.final.stage().empty());
  EXPECT_GT(build.final.elapsed_seconds(), 0.0);
  v1::GetCollectionRequest request;
  *request.mutable_ref() = Ref("stages");
  v1::CollectionInfo info;
  ASSERT_TRUE(stubs_->collections->GetCollection(Context().get(), request, &info).ok());
  EXPECT_EQ(info.version(), 1u);
  EXPECT_EQ(info.shapes_size(), 6);
  EXPECT_GT(info.snapshot_bytes(), 0u);
}

TEST_F(ServerTest, SampleMapEqualsTheLibrarysMap) {
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{3, 2}, std::pair{4, 4}}) {
    const MapResult map = ReadMap(*stubs_, MapRequest(i, j, v1::MAP_LEVEL_SAMPLES));
    ASSERT_TRUE(map.status.ok()) << map.status.error_message();
    std::vector<int> expected_source, expected_target;
    PointMap phi(shape(i).num_samples());
    if (i == j) {
      for (int s = 0; s < shape(i).num_samples(); ++s) phi[s] = s;
    } else {
      phi = *built_->maps->network.MapSamples(i, j);
    }
    for (int s = 0; s < shape(i).num_samples(); ++s) {
      if (phi[s] == kUnmapped) continue;
      expected_source.push_back(shape(i).samples[s]);
      expected_target.push_back(shape(j).samples[phi[s]]);
    }
    EXPECT_EQ(map.source_vertices, expected_source);
    EXPECT_EQ(map.target_vertices, expected_target);
    EXPECT_LE(map.largest_chunk_bytes, size_t{1} << 20);
    EXPECT_THAT(map.versions, ::testing::Each(1u));
  }
}

TEST_F(ServerTest, VertexMapEqualsTheLibrarysDenseMap) {
  const MapResult first = ReadMap(*stubs_, MapRequest(1, 2, v1::MAP_LEVEL_VERTICES));
  ASSERT_TRUE(first.status.ok()) << first.status.error_message();
  EXPECT_EQ(first.target_vertices, DenseMap(1, 2));
  EXPECT_TRUE(first.source_vertices.empty());
  // The second read comes from the cache, and is the same.
  const MapResult second = ReadMap(*stubs_, MapRequest(1, 2, v1::MAP_LEVEL_VERTICES));
  EXPECT_EQ(second.target_vertices, first.target_vertices);
}

// A server whose stream message bound is lowered to 512 bytes serves the same
// collection: a dense map and the cycle errors span many chunks, each within the bound
// (counted in bytes), and reassemble to what the default server sends; a StreamLookup
// answer that would outgrow it is refused on its own, and the stream goes on.
TEST_F(ServerTest, StreamsKeepEveryMessageWithinALoweredBound) {
  const fs::path data = *root_ / "small_chunks";
  fs::create_directories(data / "collections");
  fs::copy(*root_ / "data/collections/demo", data / "collections/demo",
           fs::copy_options::recursive);
  server::ServerOptions options;
  options.limits.max_stream_message_bytes = 512;
  auto server = StartServer(data, options);
  ASSERT_NE(server, nullptr);
  Stubs stubs("127.0.0.1:" + std::to_string(server->port()));
  const MapResult dense = ReadMap(stubs, MapRequest(1, 2, v1::MAP_LEVEL_VERTICES));
  ASSERT_TRUE(dense.status.ok()) << dense.status.error_message();
  EXPECT_EQ(dense.target_vertices, DenseMap(1, 2));
  EXPECT_GE(dense.chunks, static_cast<int>(shape(1).mesh.num_vertices() * 2 / 512));
  EXPECT_LE(dense.largest_chunk_bytes, 512u);
  const MapResult samples = ReadMap(stubs, MapRequest(0, 3, v1::MAP_LEVEL_SAMPLES));
  ASSERT_TRUE(samples.status.ok()) << samples.status.error_message();
  EXPECT_LE(samples.largest_chunk_bytes, 512u);
  EXPECT_EQ(samples.target_vertices,
            ReadMap(*stubs_, MapRequest(0, 3, v1::MAP_LEVEL_SAMPLES)).target_vertices);

  const CycleErrors cycles = ReadCycleErrors(stubs, shape(2).name);
  ASSERT_TRUE(cycles.status.ok()) << cycles.status.error_message();
  EXPECT_GT(cycles.chunks, 2);
  EXPECT_LE(cycles.largest_chunk_bytes, 512u);
  const CycleErrors whole = ReadCycleErrors(*stubs_, shape(2).name);
  ASSERT_EQ(cycles.cycles.size(), whole.cycles.size());
  for (size_t k = 0; k < whole.cycles.size(); ++k) {
    EXPECT_EQ(cycles.cycles[k].SerializeAsString(), whole.cycles[k].SerializeAsString());
  }

  auto context = Context();
  auto stream = stubs.maps->StreamLookup(context.get());
  ASSERT_TRUE(stream->Write(LookupRequest(200, 1)));  // about 4 kB of images
  ASSERT_TRUE(stream->Write(LookupRequest(5, 2)));
  stream->WritesDone();
  v1::StreamLookupResponse response;
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_EQ(response.request_id(), 1u);
  EXPECT_EQ(response.status().code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(response.status().message(), HasSubstr("outgrows"));
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_EQ(response.request_id(), 2u);
  EXPECT_EQ(response.response().images_size(), 5);
  EXPECT_LE(response.ByteSizeLong(), 512u);
  EXPECT_FALSE(stream->Read(&response));
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServerTest, DeadlinesAndCancellationEndTheCallNotTheServer) {
  // An uncached dense map takes far longer than 1 ms to compute.
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(1));
    auto reader =
        stubs_->maps->GetMap(&context, MapRequest(4, 5, v1::MAP_LEVEL_VERTICES));
    v1::MapChunk chunk;
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }
  {
    grpc::ClientContext context;
    auto reader =
        stubs_->maps->GetMap(&context, MapRequest(5, 4, v1::MAP_LEVEL_VERTICES));
    context.TryCancel();
    v1::MapChunk chunk;
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  EXPECT_TRUE(ReadMap(*stubs_, MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES)).status.ok());
}

TEST_F(ServerTest, GetMapsStreamsEachDistinctPairOnce) {
  v1::GetMapsRequest request;
  *request.mutable_ref() = Ref("demo");
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  for (int k = 0; k < 3; ++k) {
    v1::ShapePair* pair = request.add_pairs();
    pair->set_source(shape(0).name);
    pair->set_target(shape(k == 2 ? 2 : 1).name);
  }
  auto context = Context();
  auto reader = stubs_->maps->GetMaps(context.get(), request);
  v1::MapChunk chunk;
  std::vector<std::string> targets;
  while (reader->Read(&chunk)) {
    if (chunk.last()) targets.push_back(chunk.target());
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(targets, (std::vector<std::string>{shape(1).name, shape(2).name}));
}

TEST_F(ServerTest, RandomLookupsEqualTheMap) {
  const int i = 2, j = 5;
  const PointMap phi = *built_->maps->network.MapSamples(i, j);
  std::mt19937 random(7);
  v1::LookupPointsRequest request;
  *request.mutable_ref() = Ref("demo");
  request.set_source(shape(i).name);
  request.set_target(shape(j).name);
  for (int k = 0; k < 1000; ++k) {
    request.add_vertices(static_cast<int>(random() % shape(i).mesh.num_vertices()));
  }
  v1::LookupPointsResponse response;
  ASSERT_TRUE(stubs_->maps->LookupPoints(Context().get(), request, &response).ok());
  ASSERT_EQ(response.images_size(), 1000);
  for (int k = 0; k < 1000; ++k) {
    const v1::PointImage& image = response.images(k);
    const int sample = shape(i).vertex_to_sample[request.vertices(k)];
    EXPECT_EQ(image.source_sample(), sample);
    EXPECT_EQ(image.target_sample(), phi[sample]);
    EXPECT_EQ(image.target_vertex(), shape(j).samples[phi[sample]]);
    EXPECT_TRUE(image.route().empty());  // the route is opt-in
  }
}

// Samples are looked up as they are (after the vertices), each the image phi_ij gives
// it; a sample out of range is refused naming the field.
TEST_F(ServerTest, LookupsOfSamplesEqualTheMap) {
  const int i = 1, j = 4;
  const PointMap phi = *built_->maps->network.MapSamples(i, j);
  v1::LookupPointsRequest request;
  *request.mutable_ref() = Ref("demo");
  request.set_source(shape(i).name);
  request.set_target(shape(j).name);
  request.add_vertices(5);
  for (int s = 0; s < shape(i).num_samples(); ++s) request.add_samples(s);
  v1::LookupPointsResponse response;
  ASSERT_TRUE(stubs_->maps->LookupPoints(Context().get(), request, &response).ok());
  ASSERT_EQ(response.images_size(), 1 + shape(i).num_samples());
  EXPECT_EQ(response.images(0).source_vertex(), 5);
  for (int s = 0; s < shape(i).num_samples(); ++s) {
    const v1::PointImage& image = response.images(1 + s);
    EXPECT_EQ(image.source_sample(), s);
    EXPECT_EQ(image.source_vertex(), shape(i).samples[s]);
    EXPECT_EQ(image.target_sample(), phi[s]);
    EXPECT_EQ(image.target_vertex(), shape(j).samples[phi[s]]);
  }
  request.clear_vertices();
  request.clear_samples();
  request.add_samples(shape(i).num_samples());
  const grpc::Status bad =
      stubs_->maps->LookupPoints(Context().get(), request, &response);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad.error_message(), HasSubstr("samples[0]"));
}

// GetMaps with `initial`: the model graph's initial maps, in its order when no pair is
// asked; an asked pair without one streams one empty chunk; sample level only.
TEST_F(ServerTest, GetMapsOfInitialMapsEqualTheModelGraph) {
  ASSERT_TRUE(built_->initial.has_value());
  v1::GetMapsRequest request;
  *request.mutable_ref() = Ref("demo");
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  request.set_initial(true);
  std::vector<std::pair<std::string, std::string>> pairs;
  std::vector<int> sources, targets;
  auto context = Context();
  auto reader = stubs_->maps->GetMaps(context.get(), request);
  v1::MapChunk chunk;
  while (reader->Read(&chunk)) {
    EXPECT_TRUE(chunk.initial());
    if (chunk.first_row() == 0) pairs.emplace_back(chunk.source(), chunk.target());
    sources.insert(sources.end(), chunk.source_vertices().begin(),
                   chunk.source_vertices().end());
    targets.insert(targets.end(), chunk.target_vertices().begin(),
                   chunk.target_vertices().end());
  }
  ASSERT_TRUE(reader->Finish().ok());
  std::vector<std::pair<std::string, std::string>> expected_pairs;
  std::vector<int> expected_sources, expected_targets;
  for (const InitialMap& map : built_->initial->maps()) {
    expected_pairs.emplace_back(shape(map.source).name, shape(map.target).name);
    for (int s = 0; s < shape(map.source).num_samples(); ++s) {
      if (map.map[s] == kUnmapped) continue;
      expected_sources.push_back(shape(map.source).samples[s]);
      expected_targets.push_back(shape(map.target).samples[map.map[s]]);
    }
  }
  EXPECT_EQ(pairs, expected_pairs);
  EXPECT_EQ(sources, expected_sources);
  EXPECT_EQ(targets, expected_targets);

  // A pair without an initial map (a shape to itself): one empty chunk.
  v1::ShapePair* self = request.add_pairs();
  self->set_source(shape(2).name);
  self->set_target(shape(2).name);
  auto self_context = Context();
  auto self_reader = stubs_->maps->GetMaps(self_context.get(), request);
  ASSERT_TRUE(self_reader->Read(&chunk));
  EXPECT_EQ(chunk.total_rows(), 0u);
  EXPECT_TRUE(chunk.last());
  EXPECT_FALSE(self_reader->Read(&chunk));
  EXPECT_TRUE(self_reader->Finish().ok());

  request.set_level(v1::MAP_LEVEL_VERTICES);
  auto dense_context = Context();
  auto dense_reader = stubs_->maps->GetMaps(dense_context.get(), request);
  EXPECT_FALSE(dense_reader->Read(&chunk));
  EXPECT_EQ(dense_reader->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(ServerTest, StreamLookupAnswersEachRequestWithItsOwnStatus) {
  auto context = Context();
  auto stream = stubs_->maps->StreamLookup(context.get());
  for (int k = 0; k < 6; ++k) {
    v1::LookupPointsRequest request;
    *request.mutable_ref() = Ref("demo");
    request.set_request_id(100 + k);
    request.set_source(shape(0).name);
    request.set_target(k == 3 ? "no_such_shape" : shape(1).name);
    request.add_vertices(k);
    request.set_with_route(k == 4);
    ASSERT_TRUE(stream->Write(request));
  }
  stream->WritesDone();
  v1::StreamLookupResponse response;
  std::vector<uint64_t> ids;
  while (stream->Read(&response)) {
    ids.push_back(response.request_id());
    if (response.request_id() == 103) {
      EXPECT_EQ(response.status().code(), grpc::StatusCode::NOT_FOUND);
      EXPECT_THAT(response.status().message(), HasSubstr("no_such_shape"));
    } else {
      ASSERT_TRUE(response.has_response());
      EXPECT_EQ(response.version(), 1u);
      EXPECT_EQ(response.response().images_size(), 1);
      if (response.request_id() == 104) {
        EXPECT_EQ(response.response().images(0).route(0), shape(0).name);
      }
    }
  }
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(ids, (std::vector<uint64_t>{100, 101, 102, 103, 104, 105}));
}

// Requests over kInlineLookupPoints are answered on the worker pool, in request order
// with the small ones around them, and equal the unary answers.
TEST_F(ServerTest, BigStreamLookupsAnswerInOrderFromThePool) {
  const int big = server::kInlineLookupPoints + 500;
  ASSERT_LE(big, 5000);  // the suite's max_lookup_points
  v1::LookupPointsResponse expected;
  ASSERT_TRUE(
      stubs_->maps->LookupPoints(Context().get(), LookupRequest(big, 0), &expected).ok());
  auto context = Context();
  auto stream = stubs_->maps->StreamLookup(context.get());
  for (uint64_t id = 0; id < 6; ++id) {
    ASSERT_TRUE(stream->Write(LookupRequest(id % 2 == 0 ? big : 3, id)));
  }
  stream->WritesDone();
  v1::StreamLookupResponse response;
  for (uint64_t id = 0; id < 6; ++id) {
    ASSERT_TRUE(stream->Read(&response));
    EXPECT_EQ(response.request_id(), id);
    ASSERT_TRUE(response.has_response()) << response.status().message();
    if (id % 2 == 0) {
      EXPECT_EQ(response.response().SerializeAsString(), expected.SerializeAsString());
    } else {
      EXPECT_EQ(response.response().images_size(), 3);
    }
  }
  EXPECT_FALSE(stream->Read(&response));
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServerTest, CycleStatsEqualTheLibrarysQualityReport) {
  v1::GetCycleStatsRequest request;
  *request.mutable_ref() = Ref("demo");
  v1::CycleStats stats;
  ASSERT_TRUE(stubs_->maps->GetCycleStats(Context().get(), request, &stats).ok());
  const QualityReport expected =
      *EvaluateQuality(built_->maps->network, built_->shapes, built_->sigma);
  EXPECT_DOUBLE_EQ(stats.neighbor().mean(), expected.neighbor.mean);
  EXPECT_DOUBLE_EQ(stats.cycle().max(), expected.cycle.max);
  EXPECT_DOUBLE_EQ(stats.qual_cycle(), expected.qual_cycle);
  ASSERT_EQ(stats.shapes_size(), 6);
  EXPECT_DOUBLE_EQ(stats.shapes(3).cycle().mean(), expected.per_shape[3].cycle.mean);
}

TEST_F(ServerTest, CycleErrorsAreThoseOfComposedMaps) {
  const CycleErrors read = ReadCycleErrors(*stubs_, shape(0).name);
  ASSERT_TRUE(read.status.ok()) << read.status.error_message();
  EXPECT_EQ(read.chunks, 1);
  const std::vector<v1::CycleError>& cycles = read.cycles;
  ASSERT_EQ(cycles.size(), 5u + 5u * 4u);  // 2-cycles, then 3-cycles, from shape 0
  // Brute force: compose the sample maps by hand for one 2-cycle and one 3-cycle.
  const Network& network = built_->maps->network;
  for (const v1::CycleError& cycle : {cycles[0], cycles.back()}) {
    std::vector<int> ids;
    for (const std::string& name : cycle.shapes()) ids.push_back(built_->FindShape(name));
    ids.push_back(0);
    double sum = 0.0;
    int count = 0;
    for (int s = 0; s < shape(0).num_samples(); ++s) {
      int point = s;
      for (size_t k = 0; k + 1 < ids.size(); ++k) {
        point = network.Lookup(ids[k], point, ids[k + 1], false)->image;
      }
      sum += shape(0).distances(s, point) / built_->sigma;
      ++count;
    }
    EXPECT_NEAR(cycle.mean_error(), sum / count, 1e-6);
  }
}

TEST_F(ServerTest, TransferEqualsAGatherThroughTheDenseMap) {
  const int source = 0, target = 3;
  const int nv = shape(source).mesh.num_vertices();
  auto context = Context();
  auto stream = stubs_->transfer->TransferAttributes(context.get());
  v1::TransferRequest header;
  *header.mutable_header()->mutable_ref() = Ref("demo");
  header.mutable_header()->set_source(shape(source).name);
  header.mutable_header()->set_target(shape(target).name);
  auto* color = header.mutable_header()->add_channels();
  color->set_name("color");
  color->set_kind(v1::ATTRIBUTE_KIND_COLOR);
  auto* label = header.mutable_header()->add_channels();
  label->set_name("part");
  label->set_kind(v1::ATTRIBUTE_KIND_LABEL);
  ASSERT_TRUE(stream->Write(header));
  // Two chunks per channel, in vertex order.
  for (const int half : {0, 1}) {
    const int begin = half == 0 ? 0 : nv / 2, end = half == 0 ? nv / 2 : nv;
    v1::TransferRequest values, labels;
    values.mutable_chunk()->set_channel(0);
    values.mutable_chunk()->set_first_vertex(begin);
    labels.mutable_chunk()->set_channel(1);
    labels.mutable_chunk()->set_first_vertex(begin);
    for (int v = begin; v < end; ++v) {
      for (int c = 0; c < 3; ++c) values.mutable_chunk()->add_values(v + 0.25 * c);
      labels.mutable_chunk()->add_labels(v % 7);
    }
    ASSERT_TRUE(stream->Write(values));
    ASSERT_TRUE(stream->Write(labels));
  }
  stream->WritesDone();
  v1::TransferResult result;
  std::vector<double> colors;
  std::vector<int64_t> parts;
  uint32_t target_vertices = 0;
  while (stream->Read(&result)) {
    if (result.target_vertices() > 0) target_vertices = result.target_vertices();
    if (!result.has_chunk()) continue;
    if (result.chunk().channel() == 0) {
      colors.insert(colors.end(), result.chunk().values().begin(),
                    result.chunk().values().end());
    } else {
      parts.insert(parts.end(), result.chunk().labels().begin(),
                   result.chunk().labels().end());
    }
  }
  ASSERT_TRUE(stream->Finish().ok());
  const std::vector<int> phi_ji = DenseMap(target, source);
  ASSERT_EQ(target_vertices, phi_ji.size());
  ASSERT_EQ(colors.size(), 3 * phi_ji.size());
  ASSERT_EQ(parts.size(), phi_ji.size());
  for (size_t v = 0; v < phi_ji.size(); ++v) {
    EXPECT_EQ(colors[3 * v + 2], phi_ji[v] + 0.5);
    EXPECT_EQ(parts[v], phi_ji[v] % 7);
  }
}

// The status-code table of the protos, one bad request at a time; the server keeps
// serving after each.
TEST_F(ServerTest, BadRequestsGetTheirCodes) {
  const auto code_of = [](v1::GetMapRequest request) {
    return ReadMap(*stubs_, request).status.error_code();
  };
  v1::GetMapRequest request = MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES);
  request.mutable_ref()->set_collection("nope");
  EXPECT_EQ(code_of(request), grpc::StatusCode::NOT_FOUND);
  request.mutable_ref()->set_collection("Bad/Name");
  EXPECT_EQ(code_of(request), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(code_of(MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES, 99)),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(code_of(MapRequest(0, 1, v1::MAP_LEVEL_UNSPECIFIED)),
            grpc::StatusCode::INVALID_ARGUMENT);
  request = MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES);
  request.set_target("missing");
  EXPECT_EQ(code_of(request), grpc::StatusCode::NOT_FOUND);

  v1::LookupPointsRequest lookup;
  *lookup.mutable_ref() = Ref("demo");
  lookup.set_source(shape(0).name);
  lookup.set_target(shape(1).name);
  lookup.add_vertices(1);
  lookup.add_vertices(shape(0).mesh.num_vertices());
  v1::LookupPointsResponse response;
  grpc::Status status = stubs_->maps->LookupPoints(Context().get(), lookup, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("vertices[1]"));
  EXPECT_EQ(response.images_size(), 0);  // nothing answered for the good id either
  lookup.clear_vertices();
  for (int k = 0; k < 5001; ++k) lookup.add_vertices(0);
  status = stubs_->maps->LookupPoints(Context().get(), lookup, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  v1::WatchBuildRequest watch;
  watch.set_job_id("0123456789abcdef");
  auto context = Context();
  auto reader = stubs_->collections->WatchBuild(context.get(), watch);
  v1::BuildEvent event;
  EXPECT_FALSE(reader->Read(&event));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);

  // Still serving.
  EXPECT_TRUE(ReadMap(*stubs_, MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES)).status.ok());
}

TEST_F(ServerTest, MalformedUploadsAreRefused) {
  std::vector<UploadFile> files = collection_->files;
  // A chunk longer than its declared file.
  {
    std::vector<v1::BuildUpload> messages = UploadMessages("bad", files, 48);
    messages[0].mutable_header()->mutable_files(0)->set_size(10);
    v1::BuildJob job;
    auto context = Context();
    auto writer = stubs_->collections->BuildCollection(context.get(), &job);
    for (const auto& m : messages) {
      if (!writer->Write(m)) break;
    }
    writer->WritesDone();
    const grpc::Status status = writer->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(files[0].name));
  }
  // A path instead of a file name.
  files[0].name = "../evil.off";
  EXPECT_EQ(BuildOverRpc(*stubs_, "bad", files).upload.error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // A malformed mesh: the job fails naming the file, as `cmaps build` does.
  files = collection_->files;
  files[1].bytes = "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  const BuildResult build = BuildOverRpc(*stubs_, "bad", files);
  ASSERT_TRUE(build.upload.ok());
  EXPECT_EQ(build.final.state(), v1::JOB_STATE_FAILED);
  EXPECT_THAT(build.final.error().message(), HasSubstr(files[1].name));
  v1::GetCollectionRequest get;
  *get.mutable_ref() = Ref("bad");
  v1::CollectionInfo info;
  EXPECT_EQ(stubs_->collections->GetCollection(Context().get(), get, &info).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// A rebuild swaps the version while a stream of the old one runs: the stream ends
// well, every chunk from the version it started with; new requests see the new one.
TEST_F(ServerTest, VersionSwapUnderARunningStream) {
  ASSERT_EQ(BuildOverRpc(*stubs_, "swap", collection_->files).final.state(),
            v1::JOB_STATE_SUCCEEDED);
  v1::GetMapsRequest request;
  *request.mutable_ref() = Ref("swap");
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  auto context = Context();
  auto reader = stubs_->maps->GetMaps(context.get(), request);
  v1::MapChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  std::set<uint64_t> versions = {chunk.version()};
  ASSERT_EQ(BuildOverRpc(*stubs_, "swap", collection_->files).final.state(),
            v1::JOB_STATE_SUCCEEDED);
  int chunks = 1;
  while (reader->Read(&chunk)) {
    versions.insert(chunk.version());
    ++chunks;
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(chunks, 30);  // 6 x 5 pairs, one chunk each
  EXPECT_EQ(versions, std::set<uint64_t>{1});
  v1::GetMapRequest one = MapRequest(0, 1, v1::MAP_LEVEL_SAMPLES);
  one.mutable_ref()->set_collection("swap");
  EXPECT_THAT(ReadMap(*stubs_, one).versions, ::testing::Each(2u));
}

TEST_F(ServerTest, DeleteRemovesVersionsAndFiles) {
  ASSERT_EQ(BuildOverRpc(*stubs_, "gone", collection_->files).final.state(),
            v1::JOB_STATE_SUCCEEDED);
  v1::DeleteCollectionRequest request;
  *request.mutable_ref() = Ref("gone");
  v1::DeleteCollectionResponse response;
  ASSERT_TRUE(
      stubs_->collections->DeleteCollection(Context().get(), request, &response).ok());
  EXPECT_EQ(response.deleted_versions_size(), 1);
  EXPECT_FALSE(fs::exists(*root_ / "data/collections/gone"));
  EXPECT_EQ(stubs_->collections->DeleteCollection(Context().get(), request, &response)
                .error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(ServerAuthTest, TokensGuardWritesAndReads) {
  const fs::path root =
      fs::path(::testing::TempDir()) / ("auth_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "write.token") << "s3cret-write\n";
  std::ofstream(root / "read.token") << "s3cret-read\n";
  server::ServerOptions options;
  options.write_token_file = root / "write.token";
  options.read_token_file = root / "read.token";
  auto server = StartServer(root / "data", options);
  ASSERT_NE(server, nullptr);
  Stubs stubs("127.0.0.1:" + std::to_string(server->port()));
  const TestCollection collection = MakeTestCollection(root / "shapes", 3);
  EXPECT_EQ(BuildOverRpc(stubs, "c", collection.files).upload.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(BuildOverRpc(stubs, "c", collection.files, 48, "wrong").upload.error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(
      BuildOverRpc(stubs, "c", collection.files, 48, "s3cret-read").upload.error_code(),
      grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(BuildOverRpc(stubs, "c", collection.files, 48, "s3cret-write").final.state(),
            v1::JOB_STATE_SUCCEEDED);
  v1::ListCollectionsResponse list;
  EXPECT_EQ(stubs.collections->ListCollections(Context().get(), {}, &list).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  ASSERT_TRUE(
      stubs.collections->ListCollections(Context("s3cret-read").get(), {}, &list).ok());
  ASSERT_EQ(list.collections_size(), 1);
  // Health needs no token.
  auto health = grpc::health::v1::Health::NewStub(stubs.channel);
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckResponse status;
  EXPECT_TRUE(health->Check(&context, {}, &status).ok());
  server.reset();
  fs::remove_all(root);
}

// A restart serves exactly what was stored; a cancelled build leaves nothing behind.
TEST(ServerLifecycleTest, RestartServesTheSameAndCancelLeavesNothing) {
  const fs::path root =
      fs::path(::testing::TempDir()) / ("life_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const TestCollection collection = MakeTestCollection(root / "shapes", 4);
  std::vector<int> before;
  {
    auto server = StartServer(root / "data");
    Stubs stubs("127.0.0.1:" + std::to_string(server->port()));
    ASSERT_EQ(BuildOverRpc(stubs, "keep", collection.files).final.state(),
              v1::JOB_STATE_SUCCEEDED);
    v1::GetMapRequest request;
    *request.mutable_ref() = Ref("keep");
    request.set_source(
        collection.files[0].name.substr(0, collection.files[0].name.size() - 4));
    request.set_target(
        collection.files[1].name.substr(0, collection.files[1].name.size() - 4));
    request.set_level(v1::MAP_LEVEL_SAMPLES);
    before = ReadMap(stubs, request).target_vertices;
    ASSERT_FALSE(before.empty());

    // A build from the meshes alone (the slow matcher), cancelled while it runs.
    std::vector<UploadFile> meshes(collection.files.begin(), collection.files.end() - 1);
    v1::BuildJob job;
    {
      auto context = Context();
      auto writer = stubs.collections->BuildCollection(context.get(), &job);
      for (const auto& m : UploadMessages("keep", meshes, 48)) writer->Write(m);
      writer->WritesDone();
      ASSERT_TRUE(writer->Finish().ok());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    v1::CancelBuildRequest cancel;
    cancel.set_job_id(job.job_id());
    v1::BuildJob cancelled;
    ASSERT_TRUE(stubs.collections->CancelBuild(Context().get(), cancel, &cancelled).ok());
    v1::WatchBuildRequest watch;
    watch.set_job_id(job.job_id());
    auto context = Context();
    auto reader = stubs.collections->WatchBuild(context.get(), watch);
    v1::BuildEvent event;
    while (reader->Read(&event)) {
    }
    EXPECT_EQ(event.state(), v1::JOB_STATE_CANCELLED);
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root / "data/collections")) {
    if (entry.is_regular_file()) files.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(files, std::vector<std::string>{"v00000001.cmaps"});
  auto server = StartServer(root / "data");
  Stubs stubs("127.0.0.1:" + std::to_string(server->port()));
  v1::GetMapRequest request;
  *request.mutable_ref() = Ref("keep");
  request.set_source(
      collection.files[0].name.substr(0, collection.files[0].name.size() - 4));
  request.set_target(
      collection.files[1].name.substr(0, collection.files[1].name.size() - 4));
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  const MapResult after = ReadMap(stubs, request);
  EXPECT_EQ(after.target_vertices, before);
  EXPECT_THAT(after.versions, ::testing::Each(1u));
  server.reset();
  fs::remove_all(root);
}

}  // namespace
}  // namespace cmaps::testing_server
