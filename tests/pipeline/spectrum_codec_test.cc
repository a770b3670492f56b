// The matcher data of the staged build's spectra stage (pipeline/spectrum_codec.h):
// decoded exactly as computed (the matcher then gives the same map), and refused
// without a crash when damaged.
#include "cmaps/pipeline/spectrum_codec.h"

#include <gtest/gtest.h>

#include "cmaps/initial/pairwise_matcher.h"
#include "testing/initial_shapes.h"

namespace cmaps {
namespace {

using test::MakeShape;
using test::SymmetricBlob;

SpectrumOptions SmallSpectrum() {
  SpectrumOptions options;
  options.eigen.num_eigenpairs = 40;
  options.operator_size = 20;
  options.num_points = 150;
  return options;
}

class SpectrumCodecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    shape_ = MakeShape(SymmetricBlob(3), 50);
    absl::StatusOr<ShapeSpectrum> spectrum =
        ComputeShapeSpectrum(shape_, SmallSpectrum());
    ASSERT_TRUE(spectrum.ok()) << spectrum.status();
    spectrum_ = *std::move(spectrum);
    bytes_ = EncodeShapeSpectrum(spectrum_);
  }
  Shape shape_;
  ShapeSpectrum spectrum_;
  std::string bytes_;
};

TEST_F(SpectrumCodecTest, DecodesEveryFieldBitForBit) {
  const absl::StatusOr<ShapeSpectrum> decoded = DecodeShapeSpectrum(bytes_, shape_);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  const CotanLaplacian& a = spectrum_.laplacian;
  const CotanLaplacian& b = decoded->laplacian;
  EXPECT_EQ(a.component_vertices, b.component_vertices);
  EXPECT_EQ(a.vertex_to_component, b.vertex_to_component);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(Eigen::MatrixXd(a.stiffness), Eigen::MatrixXd(b.stiffness));
  EXPECT_EQ(a.stiffness.nonZeros(), b.stiffness.nonZeros());
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.summary.num_components, b.summary.num_components);
  EXPECT_EQ(spectrum_.basis.eigenvalues, decoded->basis.eigenvalues);
  EXPECT_EQ(spectrum_.basis.eigenvectors, decoded->basis.eigenvectors);
  EXPECT_EQ(spectrum_.descriptors, decoded->descriptors);
  EXPECT_EQ(spectrum_.descriptor_coefficients, decoded->descriptor_coefficients);
  EXPECT_EQ(spectrum_.multiplication_ops, decoded->multiplication_ops);
  EXPECT_EQ(spectrum_.orientation_ops, decoded->orientation_ops);
  EXPECT_EQ(spectrum_.points, decoded->points);
  EXPECT_EQ(spectrum_.sample_local, decoded->sample_local);
  EXPECT_EQ(EncodeShapeSpectrum(*decoded), bytes_);
}

// What the staged build relies on: the matcher on decoded spectra gives the same map.
TEST_F(SpectrumCodecTest, MatcherOnDecodedSpectraGivesTheSameMap) {
  const Shape other = MakeShape(test::Transformed(SymmetricBlob(3), test::SomeRotation(),
                                                  Eigen::Vector3d(0.3, -0.2, 0.1), 1.7),
                                50);
  const absl::StatusOr<ShapeSpectrum> other_spectrum =
      ComputeShapeSpectrum(other, SmallSpectrum());
  ASSERT_TRUE(other_spectrum.ok()) << other_spectrum.status();
  const absl::StatusOr<ShapeSpectrum> a = DecodeShapeSpectrum(bytes_, shape_);
  const absl::StatusOr<ShapeSpectrum> b =
      DecodeShapeSpectrum(EncodeShapeSpectrum(*other_spectrum), other);
  ASSERT_TRUE(a.ok() && b.ok());
  MatcherOptions options;
  options.zoomout.final_size = 30;
  const absl::StatusOr<PairwiseMatch> direct =
      MatchShapes(shape_, spectrum_, other, *other_spectrum, options);
  const absl::StatusOr<PairwiseMatch> decoded =
      MatchShapes(shape_, *a, other, *b, options);
  ASSERT_TRUE(direct.ok()) << direct.status();
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(direct->map, decoded->map);
  EXPECT_EQ(direct->weight, decoded->weight);
}

TEST_F(SpectrumCodecTest, TruncatedBytesAreRefused) {
  for (size_t size = 0; size < bytes_.size(); size += 1 + size / 7) {
    const absl::StatusOr<ShapeSpectrum> decoded =
        DecodeShapeSpectrum(std::string_view(bytes_).substr(0, size), shape_);
    ASSERT_FALSE(decoded.ok()) << size;
    EXPECT_TRUE(absl::IsDataLoss(decoded.status())) << decoded.status();
  }
}

TEST_F(SpectrumCodecTest, DamagedValuesAreRefused) {
  std::string magic = bytes_;
  magic[0] = 'X';
  EXPECT_TRUE(absl::IsDataLoss(DecodeShapeSpectrum(magic, shape_).status()));
  std::string version = bytes_;
  version[4] = 9;
  EXPECT_TRUE(absl::IsDataLoss(DecodeShapeSpectrum(version, shape_).status()));
  // The first component vertex id (after magic, version and the u64 count) out of range.
  std::string id = bytes_;
  const int32_t huge = 1 << 30;
  std::memcpy(id.data() + 16, &huge, sizeof huge);
  EXPECT_TRUE(absl::IsDataLoss(DecodeShapeSpectrum(id, shape_).status()));
  // Another shape (other sample count) does not fit the record.
  const Shape other = MakeShape(SymmetricBlob(3), 40);
  EXPECT_TRUE(absl::IsDataLoss(DecodeShapeSpectrum(bytes_, other).status()));
  EXPECT_TRUE(absl::IsDataLoss(DecodeShapeSpectrum(bytes_ + "x", shape_).status()));
}

}  // namespace
}  // namespace cmaps
