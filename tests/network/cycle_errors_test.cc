// CycleErrorsFrom (cmaps/network/cycle_errors.h) on a hand-made network whose maps are
// known: one base, one exact pair and one pair that maps nothing.
#include "cmaps/network/cycle_errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "testing/network_collections.h"

namespace cmaps {
namespace {

constexpr int kM = 10;

Shape Line() {
  Eigen::MatrixX3d p = Eigen::MatrixX3d::Zero(kM, 3);
  for (int s = 0; s < kM; ++s) p(s, 0) = s;
  return test::ShapeFromPoints(p);
}

SeedPair Pair(int base, int shape, bool mapped) {
  SeedPair p;
  p.base = base;
  p.shape = shape;
  p.align_weight = 1.0;
  p.in_tree = true;
  p.x.resize(kM);
  p.y.resize(kM);
  if (mapped) {
    std::iota(p.x.begin(), p.x.end(), 0);
    std::iota(p.y.begin(), p.y.end(), 0);
    p.x_weights.assign(kM, 1.0f);
    p.y_weights.assign(kM, 1.0f);
  } else {
    p.x.assign(kM, kUnmapped);
    p.y.assign(kM, kUnmapped);
    p.x_weights.assign(kM, std::numeric_limits<float>::infinity());
    p.y_weights.assign(kM, std::numeric_limits<float>::infinity());
  }
  return p;
}

TEST(CycleErrorsTest, ACycleWithNothingMappedIsTheWorstNotPerfect) {
  const std::vector<Shape> shapes(3, Line());
  absl::StatusOr<Network> network =
      Network::Create({kM, kM, kM}, {0}, {Pair(0, 1, true), Pair(0, 2, false)});
  ASSERT_TRUE(network.ok()) << network.status();
  absl::StatusOr<std::vector<CycleError>> errors =
      CycleErrorsFrom(*network, shapes, /*sigma=*/0.5, /*start=*/0,
                      /*max_three_cycles=*/10);
  ASSERT_TRUE(errors.ok()) << errors.status();
  ASSERT_EQ(errors->size(), 4u);  // (0,1), (0,2), (0,1,2), (0,2,1)
  for (const CycleError& e : *errors) {
    if (e.shapes == std::vector<int>{0, 1}) {
      EXPECT_EQ(e.mean, 0.0);  // exact maps both ways
      EXPECT_EQ(e.unmapped, 0);
    } else {
      // Every other cycle goes through shape 2, which nothing maps to or from.
      EXPECT_EQ(e.mean, std::numeric_limits<double>::infinity());
      EXPECT_EQ(e.unmapped, kM);
    }
  }
}

}  // namespace
}  // namespace cmaps
