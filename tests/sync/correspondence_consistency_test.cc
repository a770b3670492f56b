// CorrespondenceConsistency against an independent dense eigensolver, and on a map
// whose correct and random rows are known.
#include "cmaps/sync/correspondence_consistency.h"

#include <random>

#include "Eigen/Eigenvalues"
#include "gtest/gtest.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

// Map 0 -> 1 of a collection: `correct` rows with their true image, `random` rows with
// a wrong one, the rest unmapped. Returns which rows are correct.
InitialMap MixedMap(const test::Collection& c, int correct, int random,
                    std::vector<char>* is_correct, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int m = c.shapes[0].num_samples();
  InitialMap map{0, 1, 1.0, PointMap(m, kUnmapped)};
  is_correct->assign(m, 0);
  for (int s = 0; s < correct; ++s) {
    map.map[s] = c.TrueImage(0, s, 1);
    (*is_correct)[s] = 1;
  }
  for (int s = correct; s < correct + random; ++s) {
    const int truth = c.TrueImage(0, s, 1);
    int t = truth;
    while (t == truth) t = static_cast<int>(rng() % m);
    map.map[s] = t;
  }
  return map;
}

TEST(CorrespondenceConsistencyTest, CorrectRowsOutweighRandomOnes) {
  const test::Collection c = test::MakeCollection(2, 80, 0.002, 5);
  std::vector<char> is_correct;
  // 30 correct among 70: over half of the rows are outliers.
  const InitialMap map = MixedMap(c, 30, 40, &is_correct, 1);
  absl::StatusOr<std::vector<double>> w =
      CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.03);
  ASSERT_TRUE(w.ok()) << w.status();
  double min_correct = 1.0, max_random = 0.0;
  for (int s = 0; s < 80; ++s) {
    if (map.map[s] == kUnmapped) {
      EXPECT_EQ((*w)[s], 0.0);
    } else if (is_correct[s]) {
      min_correct = std::min(min_correct, (*w)[s]);
    } else {
      max_random = std::max(max_random, (*w)[s]);
    }
  }
  EXPECT_GT(min_correct, 0.6);
  EXPECT_LT(max_random, 0.3);
  EXPECT_GT(min_correct, 2.0 * max_random);
}

TEST(CorrespondenceConsistencyTest, IsTheLeadingEigenvectorOfTheAffinity) {
  const test::Collection c = test::MakeCollection(2, 30, 0.01, 7);
  std::vector<char> is_correct;
  const InitialMap map = MixedMap(c, 12, 8, &is_correct, 2);
  const double sigma = 0.1;
  absl::StatusOr<std::vector<double>> w =
      CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], sigma, 500);
  ASSERT_TRUE(w.ok()) << w.status();
  std::vector<int> rows;
  for (int s = 0; s < 30; ++s)
    if (map.map[s] != kUnmapped) rows.push_back(s);
  const int r = static_cast<int>(rows.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) {
      if (i == j) continue;
      const double gap = c.shapes[0].distances(rows[i], rows[j]) -
                         c.shapes[1].distances(map.map[rows[i]], map.map[rows[j]]);
      a(i, j) = std::exp(-gap * gap / (2 * sigma * sigma));
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(a);
  Eigen::VectorXd v = solver.eigenvectors().col(r - 1).cwiseAbs();
  v /= v.maxCoeff();
  for (int i = 0; i < r; ++i) EXPECT_NEAR((*w)[rows[i]], v[i], 1e-4) << "row " << rows[i];
}

TEST(CorrespondenceConsistencyTest, TinyMapsAndBadInput) {
  const test::Collection c = test::MakeCollection(2, 10, 0.0, 9);
  InitialMap map{0, 1, 1.0, PointMap(10, kUnmapped)};
  map.map[3] = 4;
  map.map[5] = 1;
  absl::StatusOr<std::vector<double>> w =
      CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.1);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)[3], 1.0);
  EXPECT_EQ((*w)[5], 1.0);
  EXPECT_EQ((*w)[0], 0.0);
  EXPECT_FALSE(CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.0).ok());
  EXPECT_FALSE(CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.1, 0).ok());
  map.map[3] = 10;
  EXPECT_FALSE(CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.1).ok());
  map.map.resize(9);
  EXPECT_FALSE(CorrespondenceConsistency(map, c.shapes[0], c.shapes[1], 0.1).ok());
}

}  // namespace
}  // namespace cmaps
