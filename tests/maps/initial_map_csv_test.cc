// Tests of the CSV import and export of initial maps and of the snapping rule.
#include "cmaps/maps/initial_map_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/maps/vertex_map.h"
#include "testing/fifo.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;

// Vertices on the x axis at 0, 1, 2, ...; samples and Voronoi cells given by hand.
Shape LineShape(const std::string& name, int num_vertices, std::vector<int> samples,
                std::vector<int> vertex_to_sample) {
  Shape shape;
  shape.name = name;
  shape.mesh.name = name;
  shape.mesh.vertices = Eigen::MatrixX3d::Zero(num_vertices, 3);
  for (int v = 0; v < num_vertices; ++v) shape.mesh.vertices(v, 0) = v;
  shape.samples = std::move(samples);
  shape.vertex_to_sample = std::move(vertex_to_sample);
  const int m = shape.num_samples();
  shape.distances = Eigen::MatrixXf::Zero(m, m);
  return shape;
}

// alpha: 7 vertices, samples at vertices 0 and 3, cells {0,1} and {2..6}.
// beta: 4 vertices, samples at vertices 1 and 2, cells {0,1} and {2,3}.
// gamma: 4 vertices, samples 0, 1, 2 on themselves; vertex 3 has no sample.
std::vector<Shape> Collection() {
  std::vector<Shape> shapes;
  shapes.push_back(LineShape("alpha", 7, {0, 3}, {0, 0, 1, 1, 1, 1, 1}));
  shapes.push_back(LineShape("beta", 4, {1, 2}, {0, 0, 1, 1}));
  shapes.push_back(LineShape("gamma", 4, {0, 1, 2}, {0, 1, 2, -1}));
  return shapes;
}

absl::StatusOr<std::vector<InitialMap>> Parse(const std::string& text,
                                              InitialMapCsvSummary* summary = nullptr,
                                              const InitialMapCsvOptions& options = {}) {
  const std::vector<Shape> shapes = Collection();
  std::istringstream in(text);
  return ParseInitialMapsCsv(in, shapes, options, summary);
}

TEST(InitialMapCsvTest, DefaultOptionsValidate) {
  EXPECT_TRUE(InitialMapCsvOptions().Validate().ok());
  InitialMapCsvOptions bad;
  bad.max_line_length = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(InitialMapCsvTest, SnapsRowsToSamplesByMajorityVote) {
  // alpha sample 0 (vertices 0, 1): votes beta sample 1 (vertex 2, vertex 3) twice and
  // sample 0 (vertex 0) once -> 1. alpha sample 1 gets no row -> unmapped.
  // beta -> alpha: beta sample 0 (vertex 1) -> alpha vertex 4 -> sample 1.
  InitialMapCsvSummary summary;
  const absl::StatusOr<std::vector<InitialMap>> maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "alpha,beta,0,2\n"
      "beta,alpha,1,4\n"
      "alpha,beta,1,0\n"
      "alpha,beta,1,3\n",
      &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 2u);
  const InitialMap& ab = (*maps)[0];
  EXPECT_EQ(ab.source, 0);
  EXPECT_EQ(ab.target, 1);
  EXPECT_EQ(ab.weight, 1.0);
  EXPECT_EQ(ab.map, (PointMap{1, kUnmapped}));
  const InitialMap& ba = (*maps)[1];
  EXPECT_EQ(ba.source, 1);
  EXPECT_EQ(ba.target, 0);
  EXPECT_EQ(ba.map, (PointMap{1, kUnmapped}));
  EXPECT_EQ(summary.snap.rows, 4);
  EXPECT_EQ(summary.snap.outvoted_rows, 1);
  EXPECT_EQ(summary.snap.mapped_samples, 2);
  EXPECT_EQ(summary.maps, 2);
  EXPECT_EQ(summary.lines, 5);
  EXPECT_FALSE(summary.has_weight_column);
}

TEST(InitialMapCsvTest, TiesGoToTheRowNearestToTheSampleThenToTheFirst) {
  // alpha sample 1 sits on vertex 3. Vertex 6 (distance 3) votes beta sample 0, vertex 4
  // (distance 1) votes beta sample 1: one vote each, the nearer row wins although it
  // comes second.
  absl::StatusOr<std::vector<InitialMap>> maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "alpha,beta,6,0\n"
      "alpha,beta,4,3\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ((*maps)[0].map[1], 1);
  // Vertices 2 and 4 are both at distance 1 from vertex 3: the first row wins.
  maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "alpha,beta,4,0\n"
      "alpha,beta,2,3\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ((*maps)[0].map[1], 0);
  maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "alpha,beta,2,3\n"
      "alpha,beta,4,0\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ((*maps)[0].map[1], 1);
  // The sample's own vertex (distance 0) beats any other single vote.
  maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "alpha,beta,2,3\n"
      "alpha,beta,3,0\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ((*maps)[0].map[1], 0);
}

TEST(InitialMapCsvTest, WeightIsTheMeanOfTheRowsWeights) {
  InitialMapCsvSummary summary;
  const absl::StatusOr<std::vector<InitialMap>> maps = Parse(
      "Source_Shape , target_shape,source_vertex,target_vertex,weight\r\n"
      "alpha,gamma,0,0,1\r\n"
      "\r\n"
      "  beta , gamma , 0 , 1 , 0.5 \r\n"
      "alpha,gamma,3,2,2\r\n"
      "alpha,gamma,4,2,\r\n"  // empty weight: the default 1
      "alpha,gamma,5,1,8",    // no final line break
      &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 2u);
  EXPECT_DOUBLE_EQ((*maps)[0].weight, (1.0 + 2.0 + 1.0 + 8.0) / 4.0);
  EXPECT_EQ((*maps)[0].map, (PointMap{0, 2}));  // sample 1: 2 votes for 2, 1 for 1
  EXPECT_DOUBLE_EQ((*maps)[1].weight, 0.5);
  EXPECT_EQ((*maps)[1].source, 1);
  EXPECT_EQ((*maps)[1].map, (PointMap{1, kUnmapped}));
  EXPECT_TRUE(summary.has_weight_column);
  EXPECT_EQ(summary.lines, 7);
}

TEST(InitialMapCsvTest, AcceptsByteOrderMarkAndTrailingBlankLines) {
  const absl::StatusOr<std::vector<InitialMap>> maps = Parse(
      "\xEF\xBB\xBFsource_shape,target_shape,source_vertex,target_vertex\n"
      "beta,alpha,3,0\n\n\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 1u);
  EXPECT_EQ((*maps)[0].map, (PointMap{kUnmapped, 0}));
}

TEST(InitialMapCsvTest, HeaderOnlyGivesNoMaps) {
  const absl::StatusOr<std::vector<InitialMap>> maps =
      Parse("source_shape,target_shape,source_vertex,target_vertex,weight\n");
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_TRUE(maps->empty());
}

TEST(InitialMapCsvTest, RowsOnVerticesWithoutSampleAreSkipped) {
  InitialMapCsvSummary summary;
  const absl::StatusOr<std::vector<InitialMap>> maps = Parse(
      "source_shape,target_shape,source_vertex,target_vertex\n"
      "gamma,alpha,3,0\n"  // gamma vertex 3 has no sample: skipped, map dropped
      "alpha,gamma,0,3\n"  // target vertex without sample: skipped
      "alpha,gamma,3,1\n",
      &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 1u);
  EXPECT_EQ((*maps)[0].source, 0);
  EXPECT_EQ((*maps)[0].map, (PointMap{kUnmapped, 1}));
  EXPECT_EQ(summary.snap.skipped_rows, 2);
  EXPECT_EQ(summary.dropped_maps, 1);
}

struct BadCase {
  std::string text;
  int line;  // 0: no line number expected
  std::string reason;
};

TEST(InitialMapCsvTest, EveryBadRowIsAnErrorNamingTheLineAndTheReason) {
  const std::string h = "source_shape,target_shape,source_vertex,target_vertex\n";
  const std::string h5 = "source_shape,target_shape,source_vertex,target_vertex,weight\n";
  const std::string ok = "alpha,beta,0,0\n";
  const std::vector<BadCase> cases = {
      {"", 0, "empty file"},
      {"\n  \n\r\n", 0, "empty file"},
      {"alpha,beta,0,0\n", 1, "garbled header"},
      {"source,target,sv,tv\n", 1, "garbled header"},
      {"source_shape,target_shape,source_vertex\n", 1, "header"},
      {"source_shape,target_shape,source_vertex,target_vertex,weight,x\n", 1, "header"},
      {"source_shape,target_shape,target_vertex,source_vertex\n", 1, "garbled header"},
      {h + ok + "delta,beta,0,0\n", 3, "unknown source shape 'delta'"},
      {h + ok + "alpha,Beta,0,0\n", 3, "unknown target shape 'Beta'"},
      {h + "alpha,alpha,0,1\n", 2, "same shape"},
      {h + "alpha,beta,7,0\n", 2, "source_vertex 7 outside [0, 7)"},
      {h + "alpha,beta,0,4\n", 2, "target_vertex 4 outside [0, 4)"},
      {h + "alpha,beta,-1,0\n", 2, "outside"},
      {h + "alpha,beta,1.5,0\n", 2, "source_vertex '1.5' is not an integer"},
      {h + "alpha,beta,0,x\n", 2, "target_vertex 'x' is not an integer"},
      {h + "alpha,beta,,0\n", 2, "not an integer"},
      {h + "alpha,beta,99999999999999999999,0\n", 2, "not an integer"},
      {h + ok + "alpha,beta,0\n", 3, "expected 4 columns, got 3"},
      {h + ok + "alpha,beta,0,0,1\n", 3, "expected 4 columns, got 5"},
      {h5 + "alpha,beta,0,0\n", 2, "expected 5 columns, got 4"},
      {h5 + "alpha,beta,0,0,nan\n", 2, "weight 'nan' outside [1e-06, 1e+06]"},
      {h5 + "alpha,beta,0,0,inf\n", 2, "outside [1e-06, 1e+06]"},
      {h5 + "alpha,beta,0,0,-1\n", 2, "outside [1e-06, 1e+06]"},
      {h5 + "alpha,beta,0,0,0\n", 2, "outside [1e-06, 1e+06]"},
      // Finite weights whose products along the diffusion's walks would overflow
      // (1e308 did, with no line named) or vanish.
      {h5 + "alpha,beta,0,0,1\n" + "alpha,beta,1,0,1e308\n", 3,
       "weight '1e308' outside [1e-06, 1e+06]"},
      {h5 + "alpha,beta,0,0,1000001\n", 2, "outside"},
      {h5 + "alpha,beta,0,0,1e-300\n", 2, "outside"},
      // Quoted fields stay whole (a NUL does not cut the message) and short.
      {h + std::string("alp\0ha,beta,0,0\n", 16), 2, "unknown source shape 'alp\\0ha'"},
      {h + "alpha," + std::string(3000, 'b') + ",0,0\n", 2,
       "unknown target shape '" + std::string(40, 'b') + "...' (3000 bytes)"},
      {h5 + "alpha,beta,0,0,heavy\n", 2, "not a number"},
      {h + ok + ok + std::string(5000, 'x') + "\n", 4, "longer than 4096"},
      {h + std::string("alpha,beta,0,0\0garbage\n", 23), 2, "not an integer"},
  };
  for (const BadCase& c : cases) {
    const absl::StatusOr<std::vector<InitialMap>> maps = Parse(c.text);
    ASSERT_FALSE(maps.ok()) << c.text;
    EXPECT_EQ(maps.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(maps.status().message(), HasSubstr(c.reason)) << c.text;
    if (c.line > 0) {
      EXPECT_THAT(maps.status().message(), HasSubstr(absl::StrCat("line ", c.line, ":")))
          << c.text;
    }
  }
}

TEST(InitialMapCsvTest, LineLengthAndRowLimits) {
  InitialMapCsvOptions options;
  options.max_line_length = 16;
  const std::string header = "source_shape,target_shape,source_vertex,target_vertex";
  options.max_line_length = static_cast<int>(header.size());
  // A line of exactly max_line_length characters (CRLF too) is accepted.
  EXPECT_TRUE(Parse(header + "\r\n", nullptr, options).ok());
  EXPECT_TRUE(Parse(header, nullptr, options).ok());
  options.max_line_length = static_cast<int>(header.size()) - 1;
  const absl::StatusOr<std::vector<InitialMap>> too_long =
      Parse(header + "\n", nullptr, options);
  ASSERT_FALSE(too_long.ok());
  EXPECT_THAT(too_long.status().message(), HasSubstr("line 1: longer than"));

  InitialMapCsvOptions rows;
  rows.max_rows = 2;
  const std::string text = header + "\nalpha,beta,0,0\nalpha,beta,1,0\n";
  EXPECT_TRUE(Parse(text, nullptr, rows).ok());
  const absl::StatusOr<std::vector<InitialMap>> too_many =
      Parse(text + "alpha,beta,2,0\n", nullptr, rows);
  ASSERT_FALSE(too_many.ok());
  EXPECT_THAT(too_many.status().message(), HasSubstr("line 4: more than max_rows"));
}

TEST(InitialMapCsvTest, DuplicateShapeNamesAreRefused) {
  std::vector<Shape> shapes = Collection();
  shapes[2].name = "alpha";
  std::istringstream in("source_shape,target_shape,source_vertex,target_vertex\n");
  EXPECT_EQ(ParseInitialMapsCsv(in, shapes).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(InitialMapCsvTest, RandomBytesNeverCrash) {
  // Garbage after a valid header and as a whole file: an error or a result, never a
  // crash (run under the sanitizer build as well).
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 300);
  const std::string alphabet = "alphbetgm,0123456789.-\n\r ";
  std::uniform_int_distribution<size_t> letter(0, alphabet.size() - 1);
  for (int trial = 0; trial < 300; ++trial) {
    std::string text;
    if (trial % 2 == 0) text = "source_shape,target_shape,source_vertex,target_vertex\n";
    const int n = length(rng);
    for (int k = 0; k < n; ++k) {
      text.push_back(trial % 3 == 0 ? static_cast<char>(byte(rng))
                                    : alphabet[letter(rng)]);
    }
    const absl::StatusOr<std::vector<InitialMap>> maps = Parse(text);
    if (maps.ok()) {
      for (const InitialMap& map : *maps) EXPECT_NE(map.source, map.target);
    }
  }
}

TEST(InitialMapCsvTest, WriterRoundTripsThroughTheReader) {
  const std::vector<Shape> shapes = Collection();
  const std::vector<std::string> names = {"alpha", "beta", "gamma"};
  std::vector<VertexMap> maps(2);
  maps[0].source = 0;
  maps[0].target = 1;
  maps[0].weight = 0.1;  // not exact in binary: written with 17 digits
  maps[0].source_vertices = {0, 1, 1, 5};
  maps[0].target_vertices = {3, 3, 0, 0};
  maps[1].source = 2;
  maps[1].target = 0;
  maps[1].weight = 3.0;
  maps[1].source_vertices = {0, 2};
  maps[1].target_vertices = {6, 1};
  std::ostringstream out;
  ASSERT_TRUE(WriteInitialMapsCsv(maps, names, out).ok());
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')), kInitialMapCsvHeader);

  std::istringstream in(out.str());
  InitialMapCsvSummary summary;
  const absl::StatusOr<std::vector<InitialMap>> read =
      ParseInitialMapsCsv(in, shapes, {}, &summary);
  ASSERT_TRUE(read.ok()) << read.status();
  ASSERT_EQ(read->size(), 2u);
  EXPECT_EQ((*read)[0].weight, 0.1);
  EXPECT_EQ((*read)[0].map, (PointMap{1, 0}));  // sample 0: 2 votes for 1, 1 for 0
  EXPECT_EQ((*read)[1].weight, 3.0);
  EXPECT_EQ((*read)[1].map, (PointMap{1, kUnmapped, 0}));
  EXPECT_EQ(summary.snap.rows, 6);

  // SnapToSamples applies the same rule to the in-memory maps.
  for (int k = 0; k < 2; ++k) {
    const absl::StatusOr<InitialMap> snapped =
        SnapToSamples(maps[k], shapes[maps[k].source], shapes[maps[k].target]);
    ASSERT_TRUE(snapped.ok()) << snapped.status();
    EXPECT_EQ(snapped->map, (*read)[k].map);
  }
}

TEST(InitialMapCsvTest, WriterRefusesWhatTheReaderCouldNotRead) {
  std::vector<VertexMap> maps(1);
  maps[0].source = 0;
  maps[0].target = 1;
  maps[0].source_vertices = {0};
  maps[0].target_vertices = {0};
  std::ostringstream out;
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a,b", "c"}, out).ok());
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{" a", "c"}, out).ok());
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a"}, out).ok());
  maps[0].target_vertices = {0, 1};
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a", "b"}, out).ok());
  maps[0].target_vertices = {-1};
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a", "b"}, out).ok());
  maps[0].target_vertices = {0};
  maps[0].weight = 0;
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a", "b"}, out).ok());
  maps[0].weight = 1e308;
  EXPECT_FALSE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a", "b"}, out).ok());
  maps[0].weight = 1;
  // Names follow base/shape_name.h: no quotes or control characters either.
  EXPECT_FALSE(
      WriteInitialMapsCsv(maps, std::vector<std::string>{"a\"b", "c"}, out).ok());
  EXPECT_FALSE(
      WriteInitialMapsCsv(maps, std::vector<std::string>{"a\tb", "c"}, out).ok());
  EXPECT_TRUE(WriteInitialMapsCsv(maps, std::vector<std::string>{"a", "b"}, out).ok());
}

TEST(InitialMapCsvTest, FileVariantsAndModelGraph) {
  const std::vector<Shape> shapes = Collection();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "initial_map_csv_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "maps.csv";
  std::vector<VertexMap> maps(2);
  maps[0].source = 0;
  maps[0].target = 1;
  maps[0].source_vertices = {0, 3};
  maps[0].target_vertices = {0, 3};
  maps[1].source = 1;
  maps[1].target = 0;
  maps[1].source_vertices = {0};
  maps[1].target_vertices = {6};
  ASSERT_TRUE(
      WriteInitialMapsCsv(maps, std::vector<std::string>{"alpha", "beta", "gamma"}, path)
          .ok());
  EXPECT_FALSE(std::filesystem::exists(dir / "maps.csv.tmp"));
  const absl::StatusOr<ModelGraph> graph = ReadModelGraphCsv(path, shapes);
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->num_shapes(), 3);
  ASSERT_NE(graph->Find(0, 1), nullptr);
  EXPECT_EQ(graph->Find(0, 1)->map, (PointMap{0, 1}));
  EXPECT_EQ(graph->Find(1, 0)->map, (PointMap{1, kUnmapped}));
  EXPECT_DOUBLE_EQ(graph->AverageValence(), 2.0 / 3.0);

  const absl::StatusOr<std::vector<InitialMap>> missing =
      ReadInitialMapsCsv(dir / "missing.csv", shapes);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  std::ofstream(dir / "bad.csv")
      << "source_shape,target_shape,source_vertex,target_vertex\n"
      << "alpha,omega,0,0\n";
  const absl::StatusOr<std::vector<InitialMap>> bad =
      ReadInitialMapsCsv(dir / "bad.csv", shapes);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("bad.csv: line 2: unknown target shape"));
  std::filesystem::remove_all(dir);
}

TEST(SnapToSamplesTest, RejectsInconsistentMaps) {
  const std::vector<Shape> shapes = Collection();
  VertexMap map;
  map.source = 0;
  map.target = 1;
  map.source_vertices = {0, 1};
  map.target_vertices = {0};
  EXPECT_FALSE(SnapToSamples(map, shapes[0], shapes[1]).ok());
  map.target_vertices = {0, 4};
  EXPECT_THAT(SnapToSamples(map, shapes[0], shapes[1]).status().message(),
              HasSubstr("target vertex 4"));
  map.target_vertices = {0, 1};
  map.source_vertices = {0, 7};
  EXPECT_THAT(SnapToSamples(map, shapes[0], shapes[1]).status().message(),
              HasSubstr("source vertex 7"));
  map.source_vertices = {0, 1};
  map.weight = -1;
  EXPECT_FALSE(SnapToSamples(map, shapes[0], shapes[1]).ok());
  map.weight = 1;
  map.target = 0;
  EXPECT_FALSE(SnapToSamples(map, shapes[0], shapes[0]).ok());
}

TEST(InitialMapCsvTest, AFifoIsRefusedWithoutBlocking) {
  const std::vector<Shape> no_shapes;
  absl::Status status = test::ReadFromFifo(
      test::TestDir() / "maps.csv",
      [&](const auto& path) { return ReadInitialMapsCsv(path, no_shapes).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
  status = test::ReadFromFifo(test::TestDir() / "graph.csv", [&](const auto& path) {
    return ReadModelGraphCsv(path, no_shapes).status();
  });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps
