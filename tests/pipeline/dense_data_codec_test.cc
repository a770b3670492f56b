// The DENS snapshot section: an exact round trip (absent shapes included), and a
// refusal, never a crash or an allocation from an unchecked count, for every kind of
// damaged bytes (the container's checksums are bypassed: the decoder itself is fed).
#include "cmaps/pipeline/dense_data_codec.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "cmaps/store/byte_io.h"
#include "testing/meshes.h"

namespace cmaps {
namespace {

class DenseDataCodecTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    PreprocessOptions preprocess;
    preprocess.num_samples = 40;
    for (const auto& [levels, name] : {std::pair{2, "small"}, std::pair{3, "large"}}) {
      absl::StatusOr<Shape> shape =
          PreprocessShape(test::OctahedronSphere(levels, name), preprocess);
      ASSERT_TRUE(shape.ok()) << shape.status();
      shapes_->push_back(*std::move(shape));
    }
    SpectrumOptions spectrum;
    spectrum.eigen.num_eigenpairs = 30;
    spectrum.operator_size = 20;
    spectrum.num_points = 60;
    data_->shapes.resize(2);
    absl::StatusOr<DenseShapeData> data =
        ComputeDenseShapeData((*shapes_)[1], spectrum, 25);
    ASSERT_TRUE(data.ok()) << data.status();
    data_->shapes[1] = *std::move(data);  // shape 0 has none
  }

  static absl::Status Decode(const std::string& bytes) {
    return DecodeDenseData(bytes, *shapes_).status();
  }

  static std::vector<Shape>* shapes_;
  static CollectionDenseData* data_;
};

std::vector<Shape>* DenseDataCodecTest::shapes_ = new std::vector<Shape>;
CollectionDenseData* DenseDataCodecTest::data_ = new CollectionDenseData;

TEST_F(DenseDataCodecTest, RoundTripIsExact) {
  const std::string bytes = EncodeDenseData(*data_);
  const absl::StatusOr<CollectionDenseData> decoded = DecodeDenseData(bytes, *shapes_);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ASSERT_EQ(decoded->shapes.size(), 2u);
  EXPECT_FALSE(decoded->shapes[0].has_value());
  ASSERT_TRUE(decoded->shapes[1].has_value());
  const DenseShapeData& a = *data_->shapes[1];
  const DenseShapeData& b = *decoded->shapes[1];
  EXPECT_EQ(a.basis, b.basis);
  EXPECT_EQ(a.component_vertices, b.component_vertices);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.sample_local, b.sample_local);
  // The layout of the header: the size is the data's, nothing more.
  const size_t expected = 4 + 4 + 4 + 1 + 1 + 4 + 4 + 4 * a.component_vertices.size() +
                          4 * a.basis.size() + 4 + 4 * a.points.size() +
                          4 * a.sample_local.size();
  EXPECT_EQ(bytes.size(), expected);
}

TEST_F(DenseDataCodecTest, EveryTruncationIsRefused) {
  const std::string bytes = EncodeDenseData(*data_);
  for (size_t size = 0; size < bytes.size(); size += (size < 64 ? 1 : 97)) {
    EXPECT_EQ(Decode(bytes.substr(0, size)).code(), absl::StatusCode::kDataLoss) << size;
  }
  EXPECT_EQ(Decode(bytes.substr(0, bytes.size() - 1)).code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(Decode(bytes + '\0').code(), absl::StatusCode::kDataLoss);  // trailing
}

TEST_F(DenseDataCodecTest, BadHeadersAreRefused) {
  const std::string bytes = EncodeDenseData(*data_);
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_EQ(Decode(magic).code(), absl::StatusCode::kDataLoss);
  std::string version = bytes;
  version[4] = 2;
  EXPECT_EQ(Decode(version).code(), absl::StatusCode::kDataLoss);
  // Data of two shapes for a collection of one.
  const std::vector<Shape> one = {(*shapes_)[0]};
  EXPECT_EQ(DecodeDenseData(bytes, one).status().code(), absl::StatusCode::kDataLoss);
  std::string flag = bytes;
  flag[12] = 2;  // shape 0's presence flag
  EXPECT_EQ(Decode(flag).code(), absl::StatusCode::kDataLoss);
}

// Offsets in the encoding of shape 1 (after the 12-byte header and shape 0's flag).
constexpr size_t kShape1 = 12 + 1 + 1;

void PutU32(std::string& bytes, size_t at, uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

TEST_F(DenseDataCodecTest, HugeCountsAreRefusedBeforeAllocating) {
  const std::string bytes = EncodeDenseData(*data_);
  for (const uint32_t huge : {0xFFFFFFFFu, 0x7FFFFFFFu, 100000u}) {
    std::string vertices = bytes;
    PutU32(vertices, kShape1, huge);  // #Vc
    EXPECT_EQ(Decode(vertices).code(), absl::StatusCode::kDataLoss) << huge;
    std::string size = bytes;
    PutU32(size, kShape1 + 4, huge);  // K
    EXPECT_EQ(Decode(size).code(), absl::StatusCode::kDataLoss) << huge;
  }
  const DenseShapeData& a = *data_->shapes[1];
  const size_t points_at =
      kShape1 + 8 + 4 * a.component_vertices.size() + 4 * a.basis.size();
  std::string points = bytes;
  PutU32(points, points_at, 0xFFFFFFFFu);
  EXPECT_EQ(Decode(points).code(), absl::StatusCode::kDataLoss);
  // A count that fits the bytes but not the shape: one point more, one id less.
  std::string shifted = bytes;
  PutU32(shifted, points_at, static_cast<uint32_t>(a.points.size() + 1));
  EXPECT_EQ(Decode(shifted).code(), absl::StatusCode::kDataLoss);
}

TEST_F(DenseDataCodecTest, BadValuesAreRefused) {
  const std::string bytes = EncodeDenseData(*data_);
  const DenseShapeData& a = *data_->shapes[1];
  const size_t ids_at = kShape1 + 8;
  const size_t basis_at = ids_at + 4 * a.component_vertices.size();
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
    std::string value = bytes;
    std::memcpy(value.data() + basis_at + 4 * 17, &bad, 4);
    EXPECT_EQ(Decode(value).code(), absl::StatusCode::kDataLoss);
  }
  std::string id = bytes;
  PutU32(id, ids_at + 4, 0xFFFFFFFFu);  // component vertex -1
  EXPECT_EQ(Decode(id).code(), absl::StatusCode::kDataLoss);
  std::string order = bytes;
  PutU32(order, ids_at + 4, 0);  // not increasing
  EXPECT_EQ(Decode(order).code(), absl::StatusCode::kDataLoss);
  std::string sample = bytes;
  PutU32(sample, bytes.size() - 4, static_cast<uint32_t>(a.num_vertices()));
  EXPECT_EQ(Decode(sample).code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace cmaps
