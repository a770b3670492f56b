// The SHPS section codec (cmaps/store/shape_codec.h): round trip, and refusal (DataLoss,
// never a crash) of every malformed input: truncations, ids out of range, and geometry
// the rest of cmaps assumes (symmetric distances with a zero diagonal, finite vertices).
#include "cmaps/store/shape_codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cmaps/store/snapshot_file.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;

// A tetrahedron, every vertex a sample, Euclidean distances / sqrt(area).
Shape Tetrahedron(const std::string& name) {
  Shape s;
  s.name = name;
  s.metric = Metric::kEuclidean;
  s.mesh.name = name;
  s.mesh.vertices.resize(4, 3);
  s.mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  s.mesh.faces.resize(4, 3);
  s.mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  s.area = 2.3660254037844384;
  s.scale = std::sqrt(s.area);
  s.samples = {3, 1, 0, 2};
  s.vertex_to_sample = {2, 1, 3, 0};
  s.distances.resize(4, 4);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      s.distances(a, b) = static_cast<float>(
          (s.mesh.vertices.row(s.samples[a]) - s.mesh.vertices.row(s.samples[b])).norm() /
          s.scale);
    }
  }
  s.max_distance = s.distances.maxCoeff();
  return s;
}

void ExpectSame(const Shape& a, const Shape& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mesh.name, b.mesh.name);
  EXPECT_EQ(a.metric, b.metric);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.vertex_to_sample, b.vertex_to_sample);
  EXPECT_EQ(a.distances, b.distances);
  EXPECT_EQ(a.max_distance, b.max_distance);
}

TEST(ShapeCodecTest, RoundTripKeepsEveryField) {
  std::vector<Shape> shapes = {Tetrahedron("a"), Tetrahedron("bb")};
  shapes[1].metric = Metric::kGeodesic;
  shapes[1].samples = {0, 1};
  shapes[1].vertex_to_sample = {0, 1, 0, 1};
  shapes[1].distances = shapes[0].distances.topLeftCorner(2, 2);
  shapes[1].max_distance = shapes[1].distances.maxCoeff();
  const absl::StatusOr<std::vector<Shape>> decoded = DecodeShapes(EncodeShapes(shapes));
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ASSERT_EQ(decoded->size(), 2u);
  for (int i = 0; i < 2; ++i) ExpectSame((*decoded)[i], shapes[i]);
  // No shapes at all is a valid section too.
  const absl::StatusOr<std::vector<Shape>> none = DecodeShapes(EncodeShapes({}));
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(ShapeCodecTest, EveryTruncationAndTrailingByteIsRefused) {
  const std::vector<Shape> shapes = {Tetrahedron("a")};
  const std::string bytes = EncodeShapes(shapes);
  for (size_t n = 0; n < bytes.size(); ++n) {
    const absl::StatusOr<std::vector<Shape>> r = DecodeShapes(bytes.substr(0, n));
    EXPECT_FALSE(r.ok()) << n;
  }
  EXPECT_EQ(DecodeShapes(bytes + "x").status().code(), absl::StatusCode::kDataLoss);
}

// Encodes one modified tetrahedron and expects DataLoss naming `what`.
void ExpectRefused(const std::function<void(Shape&)>& change, const std::string& what) {
  std::vector<Shape> shapes = {Tetrahedron("t")};
  change(shapes[0]);
  const absl::StatusOr<std::vector<Shape>> r = DecodeShapes(EncodeShapes(shapes));
  ASSERT_FALSE(r.ok()) << what;
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss) << r.status();
  EXPECT_THAT(r.status().message(), HasSubstr(what));
}

TEST(ShapeCodecTest, RefusesIdsAndSizesOutOfRange) {
  ExpectRefused([](Shape& s) { s.mesh.faces(2, 1) = 4; }, "out of range");
  ExpectRefused([](Shape& s) { s.mesh.faces(0, 0) = -1; }, "out of range");
  ExpectRefused([](Shape& s) { s.samples[1] = 7; }, "out of range");
  ExpectRefused([](Shape& s) { s.vertex_to_sample[3] = 4; }, "out of range");
  ExpectRefused([](Shape& s) { s.vertex_to_sample.pop_back(); }, "out of range");
  ExpectRefused([](Shape& s) { s.distances.conservativeResize(4, 3); }, "out of range");
  ExpectRefused([](Shape& s) { s.area = 0.0; }, "area");
  ExpectRefused([](Shape& s) { s.area = std::numeric_limits<double>::infinity(); },
                "area");
  ExpectRefused([](Shape& s) { s.distances(1, 2) = s.distances(2, 1) = -1.0f; },
                "distance");
  ExpectRefused(
      [](Shape& s) {
        s.distances(1, 2) = s.distances(2, 1) = std::numeric_limits<float>::quiet_NaN();
      },
      "distance");
}

TEST(ShapeCodecTest, RefusesDistancesThatAreNotSymmetricWithAZeroDiagonal) {
  // The sharpening and the quality measures read d(s, s') and d(s', s) as one value.
  ExpectRefused([](Shape& s) { s.distances(0, 3) += 0.25f; }, "symmetric");
  ExpectRefused([](Shape& s) { s.distances(2, 2) = 0.5f; }, "diagonal");
}

TEST(ShapeCodecTest, RefusesNonFiniteVertexCoordinates) {
  ExpectRefused(
      [](Shape& s) { s.mesh.vertices(1, 2) = std::numeric_limits<double>::quiet_NaN(); },
      "vertex");
  ExpectRefused(
      [](Shape& s) { s.mesh.vertices(3, 0) = -std::numeric_limits<double>::infinity(); },
      "vertex");
}

// Crafted snapshots whose checksums are valid, so that the container passes them on
// and only the decoder stands between them and the rest of cmaps.
absl::Status DecodeThroughASnapshot(const std::vector<Shape>& shapes) {
  SnapshotFile file;
  file.SetSection(kShapesSectionTag, EncodeShapes(shapes));
  const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(file.Serialize());
  if (!parsed.ok()) return parsed.status();
  return DecodeShapes(*parsed->FindSection(kShapesSectionTag)).status();
}

TEST(ShapeCodecTest, CraftedSnapshotsWithDuplicateOrEmptyNamesAreRefused) {
  ASSERT_TRUE(DecodeThroughASnapshot({Tetrahedron("a"), Tetrahedron("b")}).ok());
  const absl::Status twice = DecodeThroughASnapshot({Tetrahedron("a"), Tetrahedron("a")});
  EXPECT_EQ(twice.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(twice.message(), HasSubstr("two shapes are named a"));
  const absl::Status empty = DecodeThroughASnapshot({Tetrahedron("a"), Tetrahedron("")});
  EXPECT_EQ(empty.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(empty.message(), HasSubstr("empty name"));
}

TEST(ShapeCodecTest, CraftedSnapshotsWithNonFiniteVerticesAreRefused) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    std::vector<Shape> shapes = {Tetrahedron("a"), Tetrahedron("b")};
    shapes[1].mesh.vertices(2, 1) = bad;
    const absl::Status status = DecodeThroughASnapshot(shapes);
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << bad;
    EXPECT_THAT(status.message(), HasSubstr("b: vertex not finite")) << bad;
  }
}

}  // namespace
}  // namespace cmaps
