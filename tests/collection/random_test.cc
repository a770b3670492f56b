// Tests of the portable random source.
#include "collection/internal/random.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>

namespace cmaps::collection_internal {
namespace {

TEST(RandomTest, SameSeedSameDrawsAndStreamsDiffer) {
  Random a(42), b(42), c(MixSeed(42, 1));
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform();
    EXPECT_EQ(x, b.Uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  std::set<uint64_t> seeds;
  for (uint64_t stream = 0; stream < 1000; ++stream) seeds.insert(MixSeed(2012, stream));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(Random(42).Uniform(), c.Uniform());
}

TEST(RandomTest, DistributionsHaveTheRightMoments) {
  Random random(7);
  const int n = 200000;
  double mean = 0.0, square = 0.0;
  Eigen::Vector3d unit_mean = Eigen::Vector3d::Zero();
  std::vector<int> counts(5, 0);
  for (int i = 0; i < n; ++i) {
    const double z = random.Normal();
    mean += z / n;
    square += z * z / n;
    const Eigen::Vector3d u = random.UnitVector();
    ASSERT_NEAR(u.norm(), 1.0, 1e-12);
    unit_mean += u / n;
    ++counts[random.UniformInt(5)];
  }
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(square, 1.0, 0.01);
  EXPECT_LT(unit_mean.norm(), 0.01);
  for (const int count : counts) EXPECT_NEAR(count, n / 5, n / 100);
}

TEST(RandomTest, RotationsAreProperAndSpread) {
  Random random(9);
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Matrix3d r = random.Rotation();
    ASSERT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
    mean += r / 20000;
  }
  EXPECT_LT(mean.norm(), 0.05);  // Haar measure: E[R] = 0
}

}  // namespace
}  // namespace cmaps::collection_internal
