// Per-shape data of dense maps: the same values whether taken from the matcher's
// spectrum or computed alone, the basis rounded to float, and Validate refusing every
// kind of data that does not fit its shape.
#include "cmaps/initial/dense_shape_data.h"

#include <gtest/gtest.h>

#include <limits>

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

TEST(DenseShapeDataTest, FromTheSpectrumEqualsComputedAlone) {
  const Shape shape = MakeShape(SymmetricBlob(3), 50);
  const absl::StatusOr<ShapeSpectrum> spectrum =
      ComputeShapeSpectrum(shape, SmallSpectrum());
  ASSERT_TRUE(spectrum.ok()) << spectrum.status();
  const DenseShapeData from_spectrum = DenseShapeDataFromSpectrum(*spectrum, 30);
  const absl::StatusOr<DenseShapeData> alone =
      ComputeDenseShapeData(shape, SmallSpectrum(), 30);
  ASSERT_TRUE(alone.ok()) << alone.status();
  EXPECT_EQ(from_spectrum.basis, alone->basis);  // bit for bit
  EXPECT_EQ(from_spectrum.points, alone->points);
  EXPECT_EQ(from_spectrum.sample_local, alone->sample_local);
  EXPECT_EQ(from_spectrum.component_vertices, alone->component_vertices);
  ASSERT_EQ(from_spectrum.size(), 30);
  ASSERT_EQ(from_spectrum.num_vertices(), spectrum->laplacian.num_vertices());
  EXPECT_EQ(from_spectrum.points, spectrum->points);
  const Eigen::MatrixXd rounded = from_spectrum.basis.cast<double>();
  const Eigen::MatrixXd exact = spectrum->basis.eigenvectors.leftCols(30);
  EXPECT_LE((rounded - exact).cwiseAbs().maxCoeff(), 1e-6 * exact.cwiseAbs().maxCoeff());
  EXPECT_TRUE(
      from_spectrum.Validate(shape.mesh.num_vertices(), shape.num_samples()).ok());
  // A larger size than the basis keeps the whole basis.
  EXPECT_EQ(DenseShapeDataFromSpectrum(*spectrum, 500).size(), spectrum->basis.size());
}

TEST(DenseShapeDataTest, ValidateRefusesDataThatDoNotFit) {
  const Shape shape = MakeShape(SymmetricBlob(3), 50);
  const absl::StatusOr<DenseShapeData> good =
      ComputeDenseShapeData(shape, SmallSpectrum(), 30);
  ASSERT_TRUE(good.ok()) << good.status();
  const int nv = shape.mesh.num_vertices(), ns = shape.num_samples();
  ASSERT_TRUE(good->Validate(nv, ns).ok());
  EXPECT_FALSE(good->Validate(nv, ns + 1).ok());  // samples
  EXPECT_FALSE(good->Validate(nv - 1, ns).ok());  // the last component vertex
  const auto refused = [&](auto&& change) {
    DenseShapeData data = *good;
    change(data);
    return data.Validate(nv, ns).code() == absl::StatusCode::kInvalidArgument;
  };
  EXPECT_TRUE(refused([](DenseShapeData& d) {
    d.basis(3, 2) = std::numeric_limits<float>::quiet_NaN();
  }));
  EXPECT_TRUE(refused(
      [](DenseShapeData& d) { d.basis(0, 0) = std::numeric_limits<float>::infinity(); }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.component_vertices.pop_back(); }));
  EXPECT_TRUE(refused([](DenseShapeData& d) {
    std::swap(d.component_vertices[0], d.component_vertices[1]);
  }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.component_vertices[0] = -1; }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.points.clear(); }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.points[1] = d.points[0]; }));
  EXPECT_TRUE(refused([&](DenseShapeData& d) { d.points[0] = d.num_vertices(); }));
  EXPECT_TRUE(refused([&](DenseShapeData& d) { d.sample_local[2] = d.num_vertices(); }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.sample_local[2] = -2; }));
  EXPECT_TRUE(refused([](DenseShapeData& d) { d.basis.conservativeResize(3, 30); }));
  EXPECT_TRUE(
      refused([](DenseShapeData& d) { d.basis.conservativeResize(Eigen::NoChange, 1); }));
}

}  // namespace
}  // namespace cmaps
