// The INIT section codec (cmaps/store/model_graph_codec.h): round trip, and DataLoss on
// malformed bytes: truncations, shapes out of range, maps ModelGraph::AddMap refuses.
#include "cmaps/store/model_graph_codec.h"

#include <gtest/gtest.h>

#include <limits>

#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

std::vector<Shape> Shapes(std::vector<int> samples) {
  std::vector<Shape> shapes(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    shapes[i].samples.resize(samples[i]);
    shapes[i].distances = Eigen::MatrixXf::Zero(samples[i], samples[i]);
  }
  return shapes;
}

std::vector<int> Counts(const std::vector<Shape>& shapes) {
  std::vector<int> counts;
  for (const Shape& s : shapes) counts.push_back(s.num_samples());
  return counts;
}

ModelGraph Graph(const std::vector<Shape>& shapes) {
  ModelGraph graph(static_cast<int>(shapes.size()));
  InitialMap a{.source = 0, .target = 2, .weight = 0.5, .map = {1, kUnmapped, 0}};
  InitialMap b{.source = 2, .target = 1, .weight = 2.0, .map = {3, 0}};
  InitialMap c{.source = 1, .target = 0, .weight = 1.0, .map = {2, 2, kUnmapped, 0}};
  for (const InitialMap& m : {a, b, c}) EXPECT_TRUE(graph.AddMap(m, Counts(shapes)).ok());
  return graph;
}

TEST(ModelGraphCodecTest, RoundTripKeepsEveryMap) {
  const std::vector<Shape> shapes = Shapes({3, 4, 2});
  const ModelGraph graph = Graph(shapes);
  const absl::StatusOr<ModelGraph> decoded =
      DecodeModelGraph(EncodeModelGraph(graph), shapes);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ASSERT_EQ(decoded->maps().size(), graph.maps().size());
  for (size_t k = 0; k < graph.maps().size(); ++k) {
    const InitialMap& x = graph.maps()[k];
    const InitialMap& y = decoded->maps()[k];
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.target, y.target);
    EXPECT_EQ(x.weight, y.weight);
    EXPECT_EQ(x.map, y.map);
  }
  EXPECT_TRUE(DecodeModelGraph(EncodeModelGraph(ModelGraph(3)), shapes).ok());
}

TEST(ModelGraphCodecTest, EveryTruncationAndTrailingByteIsRefused) {
  const std::vector<Shape> shapes = Shapes({3, 4, 2});
  const std::string bytes = EncodeModelGraph(Graph(shapes));
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(DecodeModelGraph(bytes.substr(0, n), shapes).ok()) << n;
  }
  EXPECT_EQ(DecodeModelGraph(bytes + "x", shapes).status().code(),
            absl::StatusCode::kDataLoss);
  // The same bytes against shapes with other sample counts do not fit.
  EXPECT_FALSE(DecodeModelGraph(bytes, Shapes({3, 4, 3})).ok());
  EXPECT_FALSE(DecodeModelGraph(bytes, Shapes({3, 4})).ok());
}

std::string OneMap(uint32_t source, uint32_t target, double weight,
                   std::vector<int32_t> images) {
  ByteWriter out;
  out.Put<uint64_t>(1);
  out.Put<uint32_t>(source);
  out.Put<uint32_t>(target);
  out.Put<double>(weight);
  out.PutArray(images.data(), images.size());
  return out.Release();
}

TEST(ModelGraphCodecTest, RefusesMapsThatDoNotFit) {
  const std::vector<Shape> shapes = Shapes({2, 2});
  ASSERT_TRUE(DecodeModelGraph(OneMap(0, 1, 1.0, {1, 0}), shapes).ok());
  for (const std::string& bytes : {
           OneMap(2, 1, 1.0, {1, 0}),                                       // source
           OneMap(0, 5, 1.0, {1, 0}),                                       // target
           OneMap(0, 0, 1.0, {1, 0}),                                       // self map
           OneMap(0, 1, 0.0, {1, 0}),                                       // weight
           OneMap(0, 1, std::numeric_limits<double>::quiet_NaN(), {1, 0}),  // weight
           OneMap(0, 1, 1.0, {2, 0}),                                       // image
           OneMap(0, 1, 1.0, {-7, 0}),                                      // image
       }) {
    const absl::StatusOr<ModelGraph> r = DecodeModelGraph(bytes, shapes);
    EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss) << r.status();
  }
  // A map count beyond the bytes present is refused before anything is read.
  ByteWriter huge;
  huge.Put<uint64_t>(uint64_t{1} << 60);
  EXPECT_EQ(DecodeModelGraph(huge.Release(), shapes).status().code(),
            absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace cmaps
