// The bench's references for issue 13 on hand-built cases with known answers: the
// assignment solver against brute force, both synchronisation methods on maps made
// from known permutations with corrupted rows and a wrong whole map, and the keypoint
// map generator's corruption counts.
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "sparse/keypoint_maps.h"
#include "sparse/permutation_sync.h"

namespace cmaps::bench {
namespace {

TEST(MaxAssignmentTest, MatchesBruteForceOnSmallMatrices) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 1 + trial % 6;
    Eigen::MatrixXd score(k, k);
    for (int r = 0; r < k; ++r)
      for (int c = 0; c < k; ++c) score(r, c) = u(rng);
    std::vector<int> perm(k);
    std::iota(perm.begin(), perm.end(), 0);
    double best = -1e300;
    do {
      double total = 0.0;
      for (int r = 0; r < k; ++r) total += score(r, perm[r]);
      best = std::max(best, total);
    } while (std::next_permutation(perm.begin(), perm.end()));
    const std::vector<int> a = MaxAssignment(score);
    std::vector<int> sorted = a;
    std::sort(sorted.begin(), sorted.end());
    for (int r = 0; r < k; ++r) ASSERT_EQ(sorted[r], r) << "not a permutation";
    double total = 0.0;
    for (int r = 0; r < k; ++r) total += score(r, a[r]);
    EXPECT_NEAR(total, best, 1e-12) << "trial " << trial;
  }
}

// n shapes whose keypoint k is universe point sigma_i[k]; the true map i -> j sends k
// to sigma_j^{-1}(sigma_i(k)).
struct KnownCase {
  std::vector<std::vector<int>> sigma;
  std::vector<KeypointMap> maps;
};

KnownCase MakeCase(int n, int k_count, int wrong_rows, bool one_wrong_map, int seed) {
  std::mt19937 rng(seed);
  KnownCase c;
  for (int i = 0; i < n; ++i) {
    std::vector<int> s(k_count);
    std::iota(s.begin(), s.end(), 0);
    if (i > 0) std::shuffle(s.begin(), s.end(), rng);
    c.sigma.push_back(s);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      std::vector<int> inverse(k_count);
      for (int k = 0; k < k_count; ++k) inverse[c.sigma[j][k]] = k;
      KeypointMap map{i, j, std::vector<int>(k_count)};
      for (int k = 0; k < k_count; ++k) map.image[k] = inverse[c.sigma[i][k]];
      for (int r = 0; r < wrong_rows; ++r) {
        const int k = static_cast<int>(rng() % k_count);
        map.image[k] =
            (map.image[k] + 1 + static_cast<int>(rng() % (k_count - 1))) % k_count;
      }
      if (one_wrong_map && i == 1 && j == 2) {
        std::reverse(map.image.begin(), map.image.end());  // a whole "flipped" map
      }
      c.maps.push_back(std::move(map));
    }
  }
  return c;
}

// Every pair map implied by `sync` equals the true one.
void ExpectRecovered(const PermutationSync& sync, const KnownCase& c) {
  const int n = static_cast<int>(c.sigma.size());
  const int k_count = static_cast<int>(c.sigma[0].size());
  for (const KeypointMap& map : AllPairMaps(sync)) {
    std::vector<int> inverse(k_count);
    for (int k = 0; k < k_count; ++k) inverse[c.sigma[map.target][k]] = k;
    for (int k = 0; k < k_count; ++k) {
      EXPECT_EQ(map.image[k], inverse[c.sigma[map.source][k]])
          << map.source << " -> " << map.target << " keypoint " << k;
    }
  }
  EXPECT_EQ(AllPairMaps(sync).size(), static_cast<size_t>(n * (n - 1)));
}

TEST(PermutationSyncTest, ExactMapsAreReturnedExactly) {
  const KnownCase c = MakeCase(5, 8, 0, false, 1);
  absl::StatusOr<PermutationSync> spectral = SpectralSynchronization(5, 8, c.maps);
  ASSERT_TRUE(spectral.ok()) << spectral.status();
  ExpectRecovered(*spectral, c);
  absl::StatusOr<PermutationSync> power = ProjectedPowerSynchronization(5, 8, c.maps);
  ASSERT_TRUE(power.ok()) << power.status();
  ExpectRecovered(*power, c);
  EXPECT_EQ(power->iterations, 1);  // already a fixed point
}

// Two wrong rows in every map and one whole map wrong: the other maps outvote them.
TEST(PermutationSyncTest, OutvotesWrongRowsAndAWrongMap) {
  const KnownCase c = MakeCase(8, 10, 2, true, 2);
  // The input itself is wrong somewhere (else the test could not fail).
  int wrong = 0;
  for (const KeypointMap& map : c.maps) {
    std::vector<int> inverse(10);
    for (int k = 0; k < 10; ++k) inverse[c.sigma[map.target][k]] = k;
    for (int k = 0; k < 10; ++k) wrong += map.image[k] != inverse[c.sigma[map.source][k]];
  }
  ASSERT_GT(wrong, 56);
  absl::StatusOr<PermutationSync> spectral = SpectralSynchronization(8, 10, c.maps);
  ASSERT_TRUE(spectral.ok()) << spectral.status();
  ExpectRecovered(*spectral, c);
  absl::StatusOr<PermutationSync> power = ProjectedPowerSynchronization(8, 10, c.maps);
  ASSERT_TRUE(power.ok()) << power.status();
  ExpectRecovered(*power, c);
}

TEST(PermutationSyncTest, RefusesMapsThatDoNotFit) {
  KnownCase c = MakeCase(3, 4, 0, false, 3);
  c.maps[0].image[0] = 7;
  EXPECT_FALSE(SpectralSynchronization(3, 4, c.maps).ok());
  c.maps[0].image[0] = 0;
  c.maps[0].target = c.maps[0].source;
  EXPECT_FALSE(ProjectedPowerSynchronization(3, 4, c.maps).ok());
  EXPECT_FALSE(SpectralSynchronization(1, 4, {}).ok());
}

// The generator's counts on a keypoint collection built by hand (no meshes needed).
TEST(KeypointMapsTest, RandomRowsAndFlippedMapsAsAskedFor) {
  KeypointCollection keypoints;
  keypoints.num_keypoints = 10;
  for (int i = 0; i < 4; ++i) {
    keypoints.keypoints.push_back({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    keypoints.mirrored.push_back({9, 8, 7, 6, 5, 4, 3, 2, 1, 0});
  }
  KeypointMapsOptions options;
  options.random_fraction = 0.3;
  options.flip_fraction = 0.25;
  KeypointMapsSummary summary;
  absl::StatusOr<std::vector<KeypointMap>> maps =
      MakeKeypointMaps(keypoints, options, &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  ASSERT_EQ(maps->size(), 12u);  // all ordered pairs
  EXPECT_EQ(summary.flipped_maps, 3);
  EXPECT_EQ(summary.random_rows, 36);
  int flipped = 0;
  for (const KeypointMap& map : *maps) {
    int identity = 0, mirror = 0;
    for (int k = 0; k < 10; ++k) {
      identity += map.image[k] == k;
      mirror += map.image[k] == 9 - k;
    }
    // Exactly 3 rows differ from the map's own truth (identity or mirror).
    EXPECT_TRUE(identity == 7 || mirror == 7) << identity << " " << mirror;
    flipped += mirror == 7;
  }
  EXPECT_EQ(flipped, 3);
  // Same seed, same maps; another seed, other maps.
  absl::StatusOr<std::vector<KeypointMap>> again = MakeKeypointMaps(keypoints, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)[5].image, (*maps)[5].image);
  options.seed = 2;
  absl::StatusOr<std::vector<KeypointMap>> other = MakeKeypointMaps(keypoints, options);
  ASSERT_TRUE(other.ok());
  bool differs = false;
  for (size_t m = 0; m < maps->size(); ++m)
    differs |= (*other)[m].image != (*maps)[m].image;
  EXPECT_TRUE(differs);

  const std::vector<VertexMap> vertex_maps = ToVertexMaps(keypoints, *maps);
  ASSERT_EQ(vertex_maps.size(), 12u);
  EXPECT_EQ(vertex_maps[0].source_vertices.size(), 10u);

  keypoints.mirrored[1].clear();
  options.flip_fraction = 1.0;
  EXPECT_FALSE(MakeKeypointMaps(keypoints, options).ok());
}

}  // namespace
}  // namespace cmaps::bench
