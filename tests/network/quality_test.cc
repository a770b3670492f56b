// Quality measures (eqs 16-17, Table 1 statistics) on maps between points on a circle,
// where rotations give every cycle term in closed form.
#include "cmaps/network/quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cmaps/network/network.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

constexpr int kM = 24;

double Chord(int steps) { return 2.0 * std::sin(M_PI * steps / kM); }

Shape Circle() {
  Eigen::MatrixX3d p(kM, 3);
  for (int s = 0; s < kM; ++s) {
    p.row(s) << std::cos(2 * M_PI * s / kM), std::sin(2 * M_PI * s / kM), 0.0;
  }
  return test::ShapeFromPoints(p);
}

std::vector<int> Rotation(int r) {
  std::vector<int> m(kM);
  for (int s = 0; s < kM; ++s) m[s] = ((s + r) % kM + kM) % kM;
  return m;
}

TEST(QualityTest, RotationsGiveClosedFormCycleTerms) {
  const int n = 4;
  const double sigma = 0.1;
  std::vector<Shape> shapes(n, Circle());
  std::mt19937_64 rng(3);
  std::vector<int> rot(n * n, 0);
  std::vector<std::vector<int>> phi(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      rot[i * n + j] = i == j ? 0 : static_cast<int>(rng() % 4);
      phi[i * n + j] = Rotation(rot[i * n + j]);
    }
  }
  QualityOptions options;
  options.neighbors = 2;
  absl::StatusOr<QualityReport> r = EvaluateMapQuality(shapes, phi, sigma, options);
  ASSERT_TRUE(r.ok()) << r.status();
  // Rotations are isometries: no neighbour distortion.
  EXPECT_NEAR(r->neighbor.mean, 0.0, 1e-5);
  EXPECT_NEAR(r->neighbor.max, 0.0, 1e-5);
  EXPECT_NEAR(r->qual_nb, 0.0, 1e-5);
  // A cycle moves every point by the summed rotation: d(s, s') = chord(total).
  double sum2 = 0, sum3 = 0, max_term = 0;
  int count2 = 0, count3 = 0;
  std::vector<double> shape_max(n, 0.0);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (b == a) continue;
      const double v2 = Chord(rot[a * n + b] + rot[b * n + a]) / sigma;
      sum2 += v2;
      ++count2;
      max_term = std::max(max_term, v2);
      shape_max[a] = std::max(shape_max[a], v2);
      for (int c = 0; c < n; ++c) {
        if (c == a || c == b) continue;
        const double v3 = Chord(rot[a * n + b] + rot[b * n + c] + rot[c * n + a]) / sigma;
        sum3 += v3;
        ++count3;
        max_term = std::max(max_term, v3);
        shape_max[a] = std::max(shape_max[a], v3);
      }
    }
  }
  EXPECT_EQ(r->num_two_cycles, 12);
  EXPECT_EQ(r->num_three_cycles, 24);
  EXPECT_FALSE(r->cycles_sampled);
  // 2- and 3-cycles weigh the same in the mean (not 12 : 24).
  EXPECT_NEAR(r->cycle.mean, 0.5 * (sum2 / count2 + sum3 / count3), 1e-4);
  EXPECT_NEAR(r->cycle.max, max_term, 1e-4);
  EXPECT_NEAR(r->qual_cycle, max_term, 1e-4);  // every term of a cycle is equal
  for (int a = 0; a < n; ++a) EXPECT_NEAR(r->per_shape[a].cycle_max, shape_max[a], 1e-4);
}

TEST(QualityTest, DoublingMapHasClosedFormNeighbourTerms) {
  // s -> 2s stretches every 1-step edge of A_i (k = 2: s - 1, s + 1) to 2 steps.
  const double sigma = 0.05;
  std::vector<Shape> shapes(2, Circle());
  std::vector<int> doubling(kM);
  for (int s = 0; s < kM; ++s) doubling[s] = (2 * s) % kM;
  std::vector<std::vector<int>> phi = {Rotation(0), doubling, Rotation(0), Rotation(0)};
  QualityOptions options;
  options.neighbors = 2;
  absl::StatusOr<QualityReport> r = EvaluateMapQuality(shapes, phi, sigma, options);
  ASSERT_TRUE(r.ok()) << r.status();
  const double term = (Chord(2) - Chord(1)) / sigma;
  // Map 0 -> 1 has every term equal to `term`, map 1 -> 0 none.
  EXPECT_NEAR(r->qual_nb, term, 1e-4);
  EXPECT_NEAR(r->mean_map_nb, term / 2, 1e-4);
  EXPECT_NEAR(r->neighbor.mean, term / 2, 1e-4);
  EXPECT_NEAR(r->neighbor.max, term, 1e-4);
  EXPECT_NEAR(r->per_shape[0].neighbor.mean, term, 1e-4);
  EXPECT_NEAR(r->per_shape[1].neighbor.mean, 0.0, 1e-5);
}

TEST(QualityTest, AMapWithNothingMappedIsTheWorstNotPerfect) {
  // phi_01 maps no sample: its neighbour terms and the cycles through it have nothing to
  // measure. They must not score 0 (perfect); the mapped maps keep their values.
  const double sigma = 0.1;
  std::vector<Shape> shapes(3, Circle());
  std::vector<std::vector<int>> phi(9, Rotation(0));
  phi[0 * 3 + 1].assign(kM, kUnmapped);
  phi[2 * 3 + 0] = Rotation(1);
  QualityOptions options;
  options.neighbors = 2;
  absl::StatusOr<QualityReport> r = EvaluateMapQuality(shapes, phi, sigma, options);
  ASSERT_TRUE(r.ok()) << r.status();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(r->qual_nb, inf);
  EXPECT_EQ(r->mean_map_nb, inf);
  EXPECT_EQ(r->per_shape[0].map_max, inf);
  EXPECT_EQ(r->qual_cycle, inf);  // the 2-cycle (0, 1) and the 3-cycles via phi_01
  EXPECT_EQ(r->per_shape[0].cycle_max, inf);
  EXPECT_EQ(r->per_shape[1].cycle_max, inf);  // (1, 2, 0) ends with phi_01
  EXPECT_GT(r->unmapped_terms, 0);
  // Term statistics stay over the terms that exist: phi_02 is exact, phi_20 a rotation.
  EXPECT_NEAR(r->per_shape[0].neighbor.mean, 0.0, 1e-5);
  EXPECT_TRUE(std::isfinite(r->neighbor.mean));
  EXPECT_TRUE(std::isfinite(r->cycle.mean));
  EXPECT_NEAR(r->per_shape[2].map_max, 0.0, 1e-5);
}

TEST(QualityTest, LargeCollectionsUseAFixedCycleSample) {
  const int n = 14;  // 2184 3-cycles > 1500
  std::vector<Shape> shapes(n, Circle());
  std::vector<std::vector<int>> phi(n * n);
  for (int ij = 0; ij < n * n; ++ij) phi[ij] = Rotation(ij % 3);
  absl::StatusOr<QualityReport> sampled = EvaluateMapQuality(shapes, phi, 0.1);
  ASSERT_TRUE(sampled.ok());
  EXPECT_TRUE(sampled->cycles_sampled);
  EXPECT_EQ(sampled->num_two_cycles, n * (n - 1));
  EXPECT_EQ(sampled->num_three_cycles, 1500);
  EXPECT_EQ(sampled->total_three_cycles, n * (n - 1) * (n - 2));
  absl::StatusOr<QualityReport> again = EvaluateMapQuality(shapes, phi, 0.1);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(sampled->cycle.mean, again->cycle.mean);  // same seed, same sample
  QualityOptions all;
  all.max_sampled_cycles = 1 << 20;
  absl::StatusOr<QualityReport> full = EvaluateMapQuality(shapes, phi, 0.1, all);
  ASSERT_TRUE(full.ok());
  EXPECT_FALSE(full->cycles_sampled);
  EXPECT_LE(sampled->cycle.max, full->cycle.max + 1e-9);
  EXPECT_NEAR(sampled->cycle.mean, full->cycle.mean, 0.15 * full->cycle.mean + 1e-6);
}

// EvaluateQuality streams the maps of a network (one map at a time for eq 17, only the
// cycles' maps for eq 16): it must give exactly what all maps materialised give.
TEST(QualityTest, NetworkQualityEqualsQualityOfAllItsMaps) {
  const int n = 9;
  const test::Collection c = test::MakeCollection(n, 30, 0.01, 5);
  const absl::StatusOr<Network> network =
      BuildNetwork(c.shapes, test::MakeBaseMaps(c, {0, 4}, 0.2, 0.05, 6),
                   CollectionSigma(c.shapes), NetworkOptions());
  ASSERT_TRUE(network.ok()) << network.status();
  std::vector<std::vector<int>> phi(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      absl::StatusOr<PointMap> m = network->MapSamples(i, j);
      ASSERT_TRUE(m.ok());
      phi[i * n + j] = *m;
    }
  }
  const double sigma = CollectionSigma(c.shapes);
  QualityOptions sampled;
  sampled.max_sampled_cycles = 40;  // of 72 2-cycles and 504 3-cycles
  for (const QualityOptions& options : {QualityOptions(), sampled}) {
    const absl::StatusOr<QualityReport> streamed =
        EvaluateQuality(*network, c.shapes, sigma, options);
    const absl::StatusOr<QualityReport> all =
        EvaluateMapQuality(c.shapes, phi, sigma, options);
    ASSERT_TRUE(streamed.ok() && all.ok());
    EXPECT_EQ(streamed->cycles_sampled, options.max_sampled_cycles == 40);
    EXPECT_GT(all->neighbor.mean, 0.0);  // imperfect maps: terms to compare
    EXPECT_GT(all->cycle.mean, 0.0);
    EXPECT_EQ(streamed->neighbor.mean, all->neighbor.mean);
    EXPECT_EQ(streamed->neighbor.max, all->neighbor.max);
    EXPECT_EQ(streamed->cycle.mean, all->cycle.mean);
    EXPECT_EQ(streamed->cycle.max, all->cycle.max);
    EXPECT_EQ(streamed->qual_nb, all->qual_nb);
    EXPECT_EQ(streamed->qual_cycle, all->qual_cycle);
    EXPECT_EQ(streamed->mean_map_nb, all->mean_map_nb);
    EXPECT_EQ(streamed->num_three_cycles, all->num_three_cycles);
    ASSERT_EQ(streamed->per_shape.size(), all->per_shape.size());
    for (size_t i = 0; i < all->per_shape.size(); ++i) {
      EXPECT_EQ(streamed->per_shape[i].neighbor.mean, all->per_shape[i].neighbor.mean);
      EXPECT_EQ(streamed->per_shape[i].cycle.mean, all->per_shape[i].cycle.mean);
    }
  }
}

TEST(QualityTest, RejectsMapsThatDoNotFit) {
  std::vector<Shape> shapes(2, Circle());
  std::vector<std::vector<int>> phi = {Rotation(0), Rotation(1), Rotation(0),
                                       Rotation(0)};
  EXPECT_TRUE(EvaluateMapQuality(shapes, phi, 0.1).ok());
  EXPECT_FALSE(EvaluateMapQuality(shapes, phi, 0.0).ok());
  auto bad = phi;
  bad[1][3] = kM;
  EXPECT_FALSE(EvaluateMapQuality(shapes, bad, 0.1).ok());
  bad = phi;
  bad[2].pop_back();
  EXPECT_FALSE(EvaluateMapQuality(shapes, bad, 0.1).ok());
  bad = phi;
  bad.pop_back();
  EXPECT_FALSE(EvaluateMapQuality(shapes, bad, 0.1).ok());
  QualityOptions options;
  EXPECT_TRUE(options.Validate().ok());
  options.neighbors = 0;
  EXPECT_FALSE(EvaluateMapQuality(shapes, phi, 0.1, options).ok());
  // Unmapped images are left out and counted.
  bad = phi;
  bad[1][0] = kUnmapped;
  absl::StatusOr<QualityReport> r = EvaluateMapQuality(shapes, bad, 0.1);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->unmapped_terms, 0);
}

}  // namespace
}  // namespace cmaps
