// Tests of diffusion-and-sharpening from a base shape (Sec. 3.1, eqs 1-2), on small
// hand-built collections: point clouds whose true maps are known, and a
// 3-shape chain checked against an independent dense computation.
#include "cmaps/sync/diffusion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

// M fixed random points in the unit cube with Euclidean distances: a metric without
// symmetries, so that the only isometries between two shapes are the true maps (on a
// circle every rotation would be one, and sharpening could not tell them apart). Shape
// i's sample s is point (s + offset) mod M, so the true map i -> j is the index
// rotation s -> s + offset_i - offset_j.
Eigen::MatrixX3d CloudPoints(int m) {
  Eigen::MatrixX3d points(m, 3);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  for (int p = 0; p < m; ++p) {
    for (int c = 0; c < 3; ++c) points(p, c) = coordinate(rng);
  }
  return points;
}

Shape CloudShape(int index, int m, int offset) {
  const Eigen::MatrixX3d points = CloudPoints(m);
  Shape shape;
  shape.name = "cloud" + std::to_string(index);
  shape.metric = Metric::kEuclidean;
  shape.mesh.vertices.resize(m, 3);
  shape.distances.resize(m, m);
  for (int s = 0; s < m; ++s) {
    shape.mesh.vertices.row(s) = points.row((s + offset) % m);
    shape.samples.push_back(s);
    shape.vertex_to_sample.push_back(s);
  }
  for (int s = 0; s < m; ++s) {
    for (int u = 0; u < m; ++u) {
      shape.distances(s, u) = static_cast<float>(
          (shape.mesh.vertices.row(s) - shape.mesh.vertices.row(u)).norm());
    }
  }
  shape.max_distance = shape.distances.maxCoeff();
  return shape;
}

struct Collection {
  std::vector<Shape> shapes;
  std::vector<int> offsets;
  int m = 0;
  std::vector<int> samples() const {
    std::vector<int> counts;
    for (const Shape& s : shapes) counts.push_back(s.num_samples());
    return counts;
  }
  int TrueImage(int i, int j, int s) const {
    return ((s + offsets[i] - offsets[j]) % m + m) % m;
  }
  PointMap TrueMap(int i, int j) const {
    PointMap map(m);
    for (int s = 0; s < m; ++s) map[s] = TrueImage(i, j, s);
    return map;
  }
};

Collection Clouds(int n, int m) {
  Collection c;
  c.m = m;
  for (int i = 0; i < n; ++i) {
    c.offsets.push_back((7 * i) % m);
    c.shapes.push_back(CloudShape(i, m, c.offsets.back()));
  }
  return c;
}

int RowArgmax(const SoftMap& c, int s) {
  int best = -1;
  double value = -1;
  for (SoftMap::InnerIterator it(c, s); it; ++it) {
    if (it.value() > value) {
      value = it.value();
      best = static_cast<int>(it.col());
    }
  }
  return best;
}

// Options of the first strategy of Fig. 5 without pruning: plain diffusion.
DiffusionOptions PlainDiffusion() {
  DiffusionOptions options;
  options.sharpen_during = false;
  options.sharpen_after = false;
  options.prune_threshold = 0.0;
  options.max_row_nonzeros = 0;
  return options;
}

TEST(DiffusionTest, DefaultOptionsValidate) {
  EXPECT_TRUE(DiffusionOptions().Validate().ok());
  for (const auto& change : std::vector<std::function<void(DiffusionOptions&)>>{
           [](DiffusionOptions& o) { o.t_scale = 0; },
           [](DiffusionOptions& o) { o.t_scale = std::nan(""); },
           [](DiffusionOptions& o) { o.kmax_threshold = -1; },
           [](DiffusionOptions& o) { o.max_steps = 0; },
           [](DiffusionOptions& o) { o.prune_threshold = 1.0; },
           [](DiffusionOptions& o) { o.max_row_nonzeros = -1; },
           [](DiffusionOptions& o) { o.sigma = -1; },
           [](DiffusionOptions& o) { o.sharpening.max_iterations = -1; },
       }) {
    DiffusionOptions options;
    change(options);
    EXPECT_FALSE(options.Validate().ok());
  }
}

TEST(DiffusionTest, ExactMapsGiveTheTrueImageAsArgmaxForEveryStrategy) {
  // 5 shapes, a sparse graph: a cycle in both directions plus two chords.
  const Collection c = Clouds(5, 48);
  ModelGraph graph(5);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 5; ++i) {
    pairs.emplace_back(i, (i + 1) % 5);
    pairs.emplace_back((i + 1) % 5, i);
  }
  pairs.emplace_back(0, 2);
  pairs.emplace_back(3, 1);
  for (const auto& [i, j] : pairs) {
    InitialMap map;
    map.source = i;
    map.target = j;
    map.weight = 1.0 + 0.1 * i;
    map.map = c.TrueMap(i, j);
    ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
  }
  for (const bool during : {false, true}) {
    for (const bool after : {false, true}) {
      DiffusionOptions options;
      options.sharpen_during = during;
      options.sharpen_after = after;
      for (const int base : {0, 3}) {
        const absl::StatusOr<DiffusionResult> result =
            DiffuseFromBase(graph, c.shapes, base, options);
        ASSERT_TRUE(result.ok()) << result.status();
        EXPECT_EQ(result->unreached_shapes, 0);
        EXPECT_EQ(result->empty_rows, 0);
        for (int i = 0; i < 5; ++i) {
          if (i == base) {
            EXPECT_EQ(result->soft_maps[i].rows(), 0);
            continue;
          }
          const SoftMap& map = result->soft_maps[i];
          ASSERT_EQ(map.rows(), c.m);
          ASSERT_EQ(map.cols(), c.m);
          EXPECT_GT(result->weights[i], 0.0);
          for (int s = 0; s < c.m; ++s) {
            EXPECT_EQ(RowArgmax(map, s), c.TrueImage(base, i, s))
                << "during " << during << " after " << after << " base " << base
                << " shape " << i << " row " << s;
            EXPECT_NEAR(map.row(s).sum(), 1.0, 1e-9);
          }
        }
      }
    }
  }
}

TEST(DiffusionTest, CompositionsOutvoteAWrongMap) {
  // Complete graph of 5 shapes, all maps exact except 0 -> 1, a random permutation.
  const Collection c = Clouds(5, 40);
  ModelGraph graph(5);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (i == j) continue;
      InitialMap map;
      map.source = i;
      map.target = j;
      map.map = c.TrueMap(i, j);
      if (i == 0 && j == 1) std::shuffle(map.map.begin(), map.map.end(), rng);
      ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
    }
  }
  int wrong_direct = 0;
  for (int s = 0; s < c.m; ++s)
    wrong_direct += graph.Find(0, 1)->map[s] != c.TrueImage(0, 1, s);
  ASSERT_GT(wrong_direct, c.m / 2);
  // Fig. 5's strategies: (i) none, sharpening during only, (ii) after only, (iii) both.
  // Every row comes out right, except that sharpening only after diffusion (ii) may
  // lose a few rows to the wrong map's spread mass (it did on one row of 40 here).
  for (const int variant : {0, 1, 2, 3}) {
    DiffusionOptions options;
    options.sharpen_during = variant & 1;
    options.sharpen_after = variant & 2;
    const absl::StatusOr<DiffusionResult> result =
        DiffuseFromBase(graph, c.shapes, 0, options);
    ASSERT_TRUE(result.ok()) << result.status();
    int wrong = 0;
    for (int s = 0; s < c.m; ++s) {
      wrong += RowArgmax(result->soft_maps[1], s) != c.TrueImage(0, 1, s);
    }
    EXPECT_LE(wrong, variant == 2 ? c.m / 10 : 0) << "variant " << variant;
  }
}

// Independent dense computation of eqs 1-2 without sharpening: the walks of length k
// from the base are the base's block row of A^k, where A is the n M x n M block
// matrix with block (j, i) = w_ji X_ji.
struct DenseDiffusion {
  std::vector<Eigen::MatrixXd> sums;  // sum_k alpha_k W_i^(k), M x M per shape
  int steps = 0;
};

DenseDiffusion DenseReference(const ModelGraph& graph, int m, int base, double t,
                              int steps) {
  const int n = graph.num_shapes();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n * m, n * m);
  for (const InitialMap& map : graph.maps()) {
    for (int s = 0; s < m; ++s) {
      if (map.map[s] != kUnmapped) {
        a(map.source * m + s, map.target * m + map.map[s]) = map.weight;
      }
    }
  }
  Eigen::MatrixXd walk = Eigen::MatrixXd::Zero(m, n * m);
  walk.middleCols(base * m, m).setIdentity();
  DenseDiffusion dense;
  dense.sums.assign(n, Eigen::MatrixXd::Zero(m, m));
  for (int k = 1; k <= steps; ++k) {
    walk = walk * a;
    const double alpha = std::pow(t, k) / std::tgamma(k + 1.0);
    for (int i = 0; i < n; ++i) {
      if (i != base) dense.sums[i] += alpha * walk.middleCols(i * m, m);
    }
  }
  dense.steps = steps;
  return dense;
}

TEST(DiffusionTest, PlainDiffusionOnAChainEqualsTheDenseSumOfWalks) {
  // Shapes 0 - 1 - 2 with maps both ways, partial and wrong on purpose (this is about
  // the algebra, not about correctness of the maps), distinct weights.
  const int m = 6;
  std::vector<Shape> shapes;
  for (int i = 0; i < 3; ++i) shapes.push_back(CloudShape(i, m, 0));
  const std::vector<int> samples = {m, m, m};
  ModelGraph graph(3);
  auto add = [&](int i, int j, double w, PointMap map) {
    InitialMap initial;
    initial.source = i;
    initial.target = j;
    initial.weight = w;
    initial.map = std::move(map);
    ASSERT_TRUE(graph.AddMap(initial, samples).ok());
  };
  add(0, 1, 0.5, {1, 1, kUnmapped, 4, 0, 5});
  add(1, 0, 2.0, {0, 2, 3, kUnmapped, 5, 5});
  add(1, 2, 1.5, {3, 2, 1, 0, kUnmapped, 4});
  add(2, 1, 0.8, {kUnmapped, 0, 1, 2, 3, 5});
  const double valence = 4.0 / 3.0;
  const double t = 8.0 / valence;
  // k_max from the formula: least k with t^k / k! < 0.01 (every shape is reached by
  // k = 2, far earlier).
  int expected_steps = 1;
  while (std::pow(t, expected_steps) / std::tgamma(expected_steps + 1.0) >= 0.01) {
    ++expected_steps;
  }
  ASSERT_LE(expected_steps, 20);

  for (const int base : {0, 1, 2}) {
    const absl::StatusOr<DiffusionResult> result =
        DiffuseFromBase(graph, shapes, base, PlainDiffusion());
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_DOUBLE_EQ(result->average_valence, valence);
    EXPECT_DOUBLE_EQ(result->t, t);
    EXPECT_EQ(result->steps, expected_steps);
    EXPECT_FALSE(result->hit_max_steps);
    const DenseDiffusion dense = DenseReference(graph, m, base, t, expected_steps);
    for (int i = 0; i < 3; ++i) {
      if (i == base) continue;
      const Eigen::MatrixXd& sum = dense.sums[i];
      EXPECT_NEAR(result->weights[i], sum.sum() / m, 1e-9 * sum.sum());
      const Eigen::MatrixXd got = Eigen::MatrixXd(result->soft_maps[i]);
      for (int s = 0; s < m; ++s) {
        const double mass = sum.row(s).sum();
        if (mass == 0.0) {
          EXPECT_EQ(got.row(s).norm(), 0.0) << "base " << base << " shape " << i;
          continue;
        }
        for (int u = 0; u < m; ++u) {
          EXPECT_NEAR(got(s, u), sum(s, u) / mass, 1e-12)
              << "base " << base << " shape " << i << " entry " << s << "," << u;
        }
      }
    }
  }
}

TEST(DiffusionTest, KmaxRuleStopsWhereTheFormulaSays) {
  // Complete graph on 5 clouds: G = 4.
  const Collection c = Clouds(5, 12);
  ModelGraph graph(5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (i == j) continue;
      InitialMap map;
      map.source = i;
      map.target = j;
      map.map = c.TrueMap(i, j);
      ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
    }
  }
  for (const double t_scale : {2.0, 8.0, 20.0}) {
    for (const double threshold : {0.1, 0.01, 0.001}) {
      DiffusionOptions options = PlainDiffusion();
      options.t_scale = t_scale;
      options.kmax_threshold = threshold;
      options.max_steps = 60;
      const double t = t_scale / 4.0;
      int expected = 1;
      while (std::pow(t, expected) / std::tgamma(expected + 1.0) >= threshold) ++expected;
      const absl::StatusOr<DiffusionResult> result =
          DiffuseFromBase(graph, c.shapes, 2, options);
      ASSERT_TRUE(result.ok()) << result.status();
      EXPECT_EQ(result->steps, expected) << "t " << t << " threshold " << threshold;
      ASSERT_EQ(result->step_stats.size(), static_cast<size_t>(expected));
      for (int k = 1; k <= expected; ++k) {
        const DiffusionStepStats& stats = result->step_stats[k - 1];
        EXPECT_EQ(stats.k, k);
        const double alpha = std::pow(t, k) / std::tgamma(k + 1.0);
        EXPECT_NEAR(stats.alpha, alpha, 1e-12 * alpha);
        // Row-sum preserving steps: the per-sample norm of alpha_k C^(k) is alpha_k.
        EXPECT_NEAR(stats.max_norm, alpha, 1e-9 * alpha);
        EXPECT_EQ(stats.reached_shapes, 4);
        EXPECT_DOUBLE_EQ(stats.mean_row_nonzeros, 1.0);  // exact maps stay exact
      }
      options.max_steps = 2;
      const absl::StatusOr<DiffusionResult> capped =
          DiffuseFromBase(graph, c.shapes, 2, options);
      ASSERT_TRUE(capped.ok());
      EXPECT_EQ(capped->steps, std::min(2, expected));
      EXPECT_EQ(capped->hit_max_steps, expected > 2);
    }
  }
}

TEST(DiffusionTest, KeepsStepsUntilEveryReachableShapeIsReached) {
  // A chain 0 - 1 - ... - 5 with a small t: the alpha rule alone would stop at k = 3,
  // before shape 5 (5 steps away from the base 0) gets anything.
  const Collection c = Clouds(6, 10);
  ModelGraph graph(6);
  for (int i = 0; i + 1 < 6; ++i) {
    for (const auto& [a, b] : {std::pair(i, i + 1), std::pair(i + 1, i)}) {
      InitialMap map;
      map.source = a;
      map.target = b;
      map.map = c.TrueMap(a, b);
      ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
    }
  }
  DiffusionOptions options = PlainDiffusion();
  options.t_scale = 0.5;  // t = 0.5 / (10 / 6) = 0.3: alpha_3 = 0.0045 < 0.01
  const absl::StatusOr<DiffusionResult> result =
      DiffuseFromBase(graph, c.shapes, 0, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->steps, 5);
  EXPECT_EQ(result->unreached_shapes, 0);
  for (int s = 0; s < c.m; ++s) {
    EXPECT_EQ(RowArgmax(result->soft_maps[5], s), c.TrueImage(0, 5, s));
  }
}

TEST(DiffusionTest, UnreachableShapesAndPartialMapsGiveEmptyRows) {
  const Collection c = Clouds(4, 8);
  ModelGraph graph(4);
  auto add = [&](int i, int j, PointMap map) {
    InitialMap initial;
    initial.source = i;
    initial.target = j;
    initial.map = std::move(map);
    ASSERT_TRUE(graph.AddMap(initial, c.samples()).ok());
  };
  // 0 -> 1 on two landmarks only; 1 -> 2 complete; 3 -> 0 (3 has no map entering it).
  PointMap landmarks(c.m, kUnmapped);
  landmarks[2] = c.TrueImage(0, 1, 2);
  landmarks[5] = c.TrueImage(0, 1, 5);
  add(0, 1, landmarks);
  add(1, 2, c.TrueMap(1, 2));
  add(3, 0, c.TrueMap(3, 0));
  const absl::StatusOr<DiffusionResult> result =
      DiffuseFromBase(graph, c.shapes, 0, PlainDiffusion());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->unreached_shapes, 1);
  EXPECT_EQ(result->soft_maps[3].nonZeros(), 0);
  EXPECT_EQ(result->soft_maps[3].rows(), c.m);
  EXPECT_EQ(result->weights[3], 0.0);
  EXPECT_EQ(result->empty_rows, 3 * c.m - 2 * 2);  // shapes 1, 2: 2 rows each
  for (const int i : {1, 2}) {
    EXPECT_EQ(RowArgmax(result->soft_maps[i], 2), c.TrueImage(0, i, 2));
    EXPECT_EQ(RowArgmax(result->soft_maps[i], 5), c.TrueImage(0, i, 5));
    EXPECT_EQ(result->soft_maps[i].nonZeros(), 2);
  }
  // w^(1) = coverage x w^init: the weight reflects that 2 of 8 samples are mapped.
  // Only walks 0 -> 1 (k = 1) and 0 -> 1 -> 2 (k = 2) exist: the DAG ends there.
  EXPECT_EQ(result->steps, 2);
  EXPECT_NEAR(result->weights[1], result->t * 2.0 / c.m, 1e-12);
  EXPECT_NEAR(result->weights[2], result->t * result->t / 2 * 2.0 / c.m, 1e-12);
}

TEST(DiffusionTest, PruningNeverEmptiesARow) {
  // 0 -> 2, 0 -> 3, then 2 -> 1 (true, weight 1) and 3 -> 1 (shifted by one, weight
  // 0.8): every row of W_1^(2) holds two entries, 5/9 and 4/9 of its mass, both below a
  // prune threshold of 0.6. The pruning keeps the larger (the true image), as the
  // sharpening's does, instead of dropping the row.
  const Collection c = Clouds(4, 12);
  ModelGraph graph(4);
  auto add = [&](int i, int j, PointMap map, double weight) {
    InitialMap initial;
    initial.source = i;
    initial.target = j;
    initial.weight = weight;
    initial.map = std::move(map);
    ASSERT_TRUE(graph.AddMap(initial, c.samples()).ok());
  };
  add(0, 2, c.TrueMap(0, 2), 1.0);
  add(0, 3, c.TrueMap(0, 3), 1.0);
  add(2, 1, c.TrueMap(2, 1), 1.0);
  PointMap shifted = c.TrueMap(3, 1);
  for (int& t : shifted) t = (t + 1) % c.m;
  add(3, 1, shifted, 0.8);
  DiffusionOptions options = PlainDiffusion();
  options.prune_threshold = 0.6;
  const absl::StatusOr<DiffusionResult> result =
      DiffuseFromBase(graph, c.shapes, 0, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->empty_rows, 0) << result->FullReport();
  ASSERT_EQ(result->soft_maps[1].rows(), c.m);
  for (int s = 0; s < c.m; ++s) {
    EXPECT_EQ(RowArgmax(result->soft_maps[1], s), c.TrueImage(0, 1, s)) << "row " << s;
  }
  EXPECT_EQ(result->soft_maps[1].nonZeros(), c.m);
}

TEST(DiffusionTest, SharpeningKeepsTheMapsSparserThanPlainDiffusion) {
  // Jittered maps (every image moved by -1, 0 or +1 at random) on a complete graph:
  // plain diffusion spreads the rows, sharpening throughout keeps them narrow (the
  // sparsity comparison of Fig. 5, right).
  const Collection c = Clouds(5, 40);
  ModelGraph graph(5);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> step(-1, 1);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (i == j) continue;
      InitialMap map;
      map.source = i;
      map.target = j;
      map.map = c.TrueMap(i, j);
      for (int& t : map.map) t = (t + step(rng) + c.m) % c.m;
      ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
    }
  }
  DiffusionOptions plain = PlainDiffusion();
  DiffusionOptions throughout;
  const absl::StatusOr<DiffusionResult> a = DiffuseFromBase(graph, c.shapes, 0, plain);
  const absl::StatusOr<DiffusionResult> b =
      DiffuseFromBase(graph, c.shapes, 0, throughout);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GT(a->mean_row_nonzeros, 2.0 * b->mean_row_nonzeros) << a->FullReport() << "\n"
                                                              << b->FullReport();
  // Sparser without being less right: a sharpening that kept an arbitrary entry per
  // row would be as sparse. (The jitter moves two thirds of the images to unrelated
  // points of the cloud, so neither method gets every row right.)
  int right = 0, plain_right = 0;
  for (int i = 1; i < 5; ++i) {
    for (int s = 0; s < c.m; ++s) {
      right += RowArgmax(b->soft_maps[i], s) == c.TrueImage(0, i, s);
      plain_right += RowArgmax(a->soft_maps[i], s) == c.TrueImage(0, i, s);
    }
  }
  EXPECT_GT(right, plain_right);
  // Pruning with a cap keeps plain diffusion bounded as well: without it some step's
  // rows hold more than 4 entries, with it none does.
  double widest = 0.0;
  for (const DiffusionStepStats& stats : a->step_stats) {
    widest = std::max(widest, stats.mean_row_nonzeros);
  }
  EXPECT_GT(widest, 4.0);
  plain.max_row_nonzeros = 4;
  plain.prune_threshold = 1e-4;
  const absl::StatusOr<DiffusionResult> capped =
      DiffuseFromBase(graph, c.shapes, 0, plain);
  ASSERT_TRUE(capped.ok());
  ASSERT_EQ(capped->step_stats.size(), a->step_stats.size());
  for (const DiffusionStepStats& stats : capped->step_stats) {
    EXPECT_LE(stats.mean_row_nonzeros, 4.0);
  }
}

TEST(DiffusionTest, ThreadCountDoesNotChangeTheResult) {
  const Collection c = Clouds(5, 30);
  ModelGraph graph(5);
  std::mt19937_64 rng(2);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (i == j || (i + j) % 3 == 0) continue;
      InitialMap map;
      map.source = i;
      map.target = j;
      map.map = c.TrueMap(i, j);
      std::shuffle(map.map.begin(), map.map.begin() + 8, rng);
      ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
    }
  }
  DiffusionOptions one;
  one.num_threads = 1;
  DiffusionOptions two;
  two.num_threads = 2;
  const absl::StatusOr<DiffusionResult> a = DiffuseFromBase(graph, c.shapes, 1, one);
  const absl::StatusOr<DiffusionResult> b = DiffuseFromBase(graph, c.shapes, 1, two);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(a->weights[i], b->weights[i]);
    EXPECT_EQ(Eigen::MatrixXd(a->soft_maps[i]), Eigen::MatrixXd(b->soft_maps[i]));
  }
}

TEST(DiffusionTest, RejectsInconsistentInput) {
  const Collection c = Clouds(3, 6);
  ModelGraph graph(3);
  InitialMap map;
  map.source = 0;
  map.target = 1;
  map.map = c.TrueMap(0, 1);
  ASSERT_TRUE(graph.AddMap(map, c.samples()).ok());
  const DiffusionOptions options;
  EXPECT_THAT(
      DiffuseFromBase(graph, std::span(c.shapes).first(2), 0, options).status().message(),
      HasSubstr("shapes"));
  EXPECT_FALSE(DiffuseFromBase(graph, c.shapes, 3, options).ok());
  EXPECT_FALSE(DiffuseFromBase(graph, c.shapes, -1, options).ok());
  EXPECT_THAT(DiffuseFromBase(ModelGraph(3), c.shapes, 0, options).status().message(),
              HasSubstr("G = 0"));
  DiffusionOptions bad;
  bad.max_steps = 0;
  EXPECT_FALSE(DiffuseFromBase(graph, c.shapes, 0, bad).ok());
  std::vector<Shape> fewer_samples = c.shapes;
  fewer_samples[1] = CloudShape(1, 4, 0);  // the map's images reach sample 5
  EXPECT_THAT(DiffuseFromBase(graph, fewer_samples, 0, options).status().message(),
              HasSubstr("does not fit"));
}

}  // namespace
}  // namespace cmaps
