// Tests of the sharpening operator (Sec. 3.2, eqs 3-7) against independent
// computations: a dense brute-force F, its brute-force gradient, exhaustive search over
// the vertices of the feasible set, and hand-built maps on a circle.
#include "cmaps/sync/sharpening.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "sync/internal/climbing.h"
#include "sync/internal/neighbor_objective.h"

namespace cmaps {
namespace {

using ::testing::DoubleNear;
using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------
// Independent helpers (no code shared with the implementation).

// A Shape made of points with Euclidean distances (no mesh needed).
Shape PointShape(const std::vector<Eigen::Vector3d>& points) {
  Shape shape;
  shape.metric = Metric::kEuclidean;
  const int m = static_cast<int>(points.size());
  shape.samples.resize(m);
  std::iota(shape.samples.begin(), shape.samples.end(), 0);
  shape.distances.resize(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      shape.distances(i, j) = static_cast<float>((points[i] - points[j]).norm());
    }
  }
  shape.max_distance = shape.distances.maxCoeff();
  return shape;
}

std::vector<Eigen::Vector3d> RandomPoints(int m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> points(m);
  for (auto& p : points) p = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
  return points;
}

std::vector<Eigen::Vector3d> CirclePoints(int m) {
  std::vector<Eigen::Vector3d> points(m);
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * i / m;
    points[i] = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  }
  return points;
}

std::vector<Eigen::Vector3d> LinePoints(int m) {
  std::vector<Eigen::Vector3d> points(m);
  for (int i = 0; i < m; ++i) points[i] = Eigen::Vector3d(i, 0.0, 0.0);
  return points;
}

// k nearest by sorting (distance, id), excluding s: the KnnGraph contract, recomputed.
std::vector<std::vector<int>> BruteKnn(const Eigen::MatrixXf& d, int k) {
  const int m = static_cast<int>(d.rows());
  std::vector<std::vector<int>> knn(m);
  for (int s = 0; s < m; ++s) {
    std::vector<std::pair<float, int>> order;
    for (int t = 0; t < m; ++t) {
      if (t != s) order.emplace_back(d(s, t), t);
    }
    std::sort(order.begin(), order.end());
    for (int i = 0; i < std::min<int>(k, order.size()); ++i) {
      knn[s].push_back(order[i].second);
    }
  }
  return knn;
}

// F of eq 6 by the quadruple loop over all s, s', t, t' of a dense C, A_S given as
// kNN lists.
double BruteObjective(const Eigen::MatrixXd& c, const Shape& source, const Shape& target,
                      const std::vector<std::vector<int>>& knn, double sigma) {
  double f = 0.0;
  for (int s = 0; s < c.rows(); ++s) {
    for (int s2 = 0; s2 < c.rows(); ++s2) {
      if (std::find(knn[s].begin(), knn[s].end(), s2) == knn[s].end()) continue;
      for (int t = 0; t < c.cols(); ++t) {
        for (int t2 = 0; t2 < c.cols(); ++t2) {
          const double x = static_cast<double>(source.distances(s, s2)) -
                           static_cast<double>(target.distances(t, t2));
          f += c(s, t) * std::exp(-x * x / (2.0 * sigma * sigma)) * c(s2, t2);
        }
      }
    }
  }
  return f;
}

double BruteObjective(const Eigen::MatrixXd& c, const Shape& source, const Shape& target,
                      int source_k, double sigma) {
  return BruteObjective(c, source, target, BruteKnn(source.distances, source_k), sigma);
}

// dF/dC(s,t) by the same quadruple loop: terms where (s,t) is the first or the second
// factor.
Eigen::MatrixXd BruteGradient(const Eigen::MatrixXd& c, const Shape& source,
                              const Shape& target, int source_k, double sigma) {
  const auto knn = BruteKnn(source.distances, source_k);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(c.rows(), c.cols());
  for (int s = 0; s < c.rows(); ++s) {
    for (int s2 : knn[s]) {
      for (int t = 0; t < c.cols(); ++t) {
        for (int t2 = 0; t2 < c.cols(); ++t2) {
          const double x = static_cast<double>(source.distances(s, s2)) -
                           static_cast<double>(target.distances(t, t2));
          const double k = std::exp(-x * x / (2.0 * sigma * sigma));
          g(s, t) += k * c(s2, t2);
          g(s2, t2) += k * c(s, t);
        }
      }
    }
  }
  return g;
}

// A random sparse soft map: each row gets 1..max_support entries of random mass (some
// rows left empty when empty_rows), rows summing to 1.
SoftMap RandomSoftMap(int rows, int cols, int max_support, bool empty_rows,
                      std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::uniform_int_distribution<int> col(0, cols - 1);
  std::uniform_int_distribution<int> support(1, max_support);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(rows, cols);
  for (int s = 0; s < rows; ++s) {
    if (empty_rows && s % 5 == 3) continue;
    const int n = support(rng);
    for (int i = 0; i < n; ++i) dense(s, col(rng)) += u(rng);
    dense.row(s) /= dense.row(s).sum();
  }
  return dense.sparseView();
}

SharpeningContext ContextFor(const Shape& source, const Shape& target, double sigma,
                             int source_k, int target_k) {
  SharpeningOptions options;
  options.source_neighbors = source_k;
  options.target_neighbors = target_k;
  absl::StatusOr<SharpeningContext> context =
      MakeSharpeningContext(source, target, sigma, options);
  EXPECT_TRUE(context.ok()) << context.status();
  return *context;
}

// Sharpen on input the test knows is valid: a failure is a test failure, and the
// (empty) result then makes the later checks fail too.
SoftMap SharpenOrDie(const SoftMap& c, const SharpeningContext& context,
                     const SharpeningOptions& options, SharpeningSummary* summary) {
  absl::StatusOr<SoftMap> result = Sharpen(c, context, options, summary);
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *std::move(result) : SoftMap();
}

// ---------------------------------------------------------------------------------

TEST(SharpeningOptionsTest, DefaultsValidateAndBadValuesDoNot) {
  EXPECT_TRUE(SharpeningOptions().Validate().ok());
  SharpeningOptions bad;
  bad.prune_threshold = 1.0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = SharpeningOptions();
  bad.source_neighbors = 0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = SharpeningOptions();
  bad.max_iterations = -1;
  EXPECT_FALSE(bad.Validate().ok());
  bad = SharpeningOptions();
  bad.start = SharpeningStart::kSelfLoop;
  bad.self_loop_share = 1.0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = SharpeningOptions();
  bad.relative_tolerance = std::nan("");
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(SharpeningObjectiveTest, MatchesBruteForceQuadrupleLoop) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    const Shape source = PointShape(RandomPoints(11 + trial, rng));
    const Shape target = PointShape(RandomPoints(14, rng));
    const double sigma = 0.05 + 0.05 * trial;
    const int source_k = 1 + trial % 4;
    const SharpeningContext context = ContextFor(source, target, sigma, source_k, 3);
    const SoftMap c = RandomSoftMap(source.num_samples(), 14, 4, trial % 2 == 0, rng);
    const double expected =
        BruteObjective(Eigen::MatrixXd(c), source, target, source_k, sigma);
    // The kernel is evaluated in single precision (relative error < 1e-6).
    EXPECT_THAT(SharpeningObjective(c, context), DoubleNear(expected, 1e-6 * expected))
        << "trial " << trial;
  }
}

TEST(SharpeningObjectiveTest, GradientMatchesBruteForce) {
  std::mt19937 rng(11);
  const Shape source = PointShape(RandomPoints(13, rng));
  const Shape target = PointShape(RandomPoints(10, rng));
  const double sigma = 0.15;
  const SharpeningContext context = ContextFor(source, target, sigma, 3, 3);
  const SoftMap c = RandomSoftMap(13, 10, 5, true, rng);
  const Eigen::MatrixXd dense(c);
  const Eigen::MatrixXd expected = BruteGradient(dense, source, target, 3, sigma);

  sync_internal::SparseRows rows;
  for (int s = 0; s < 13; ++s) {
    for (SoftMap::InnerIterator it(c, s); it; ++it) {
      rows.ids.push_back(static_cast<int>(it.col()));
      rows.values.push_back(it.value());
    }
    rows.offsets.push_back(static_cast<int64_t>(rows.ids.size()));
  }
  const sync_internal::SourceEdges edges =
      sync_internal::BuildSourceEdges(context.source_knn, source.distances);
  std::vector<double> gradient;
  const double f = sync_internal::EvaluateNeighborObjective(rows, edges, target.distances,
                                                            sigma, 2, &gradient);
  const double brute = BruteObjective(dense, source, target, 3, sigma);
  EXPECT_NEAR(f, brute, 1e-6 * brute);
  for (int s = 0; s < 13; ++s) {
    for (int64_t i = rows.offsets[s]; i < rows.offsets[s + 1]; ++i) {
      const double e = expected(s, rows.ids[i]);
      EXPECT_NEAR(gradient[i], e, 1e-6 * e + 1e-30) << s << " " << rows.ids[i];
    }
  }
}

TEST(KernelExpTest, MatchesExpWithinSinglePrecision) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const float q = 90.0f * static_cast<float>(i) / 200000.0f;
    const double expected = std::exp(-static_cast<double>(std::min(q, 87.0f)));
    const double got = sync_internal::KernelExpNeg(q);
    worst = std::max(worst, std::abs(got - expected) / expected);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(sync_internal::KernelExpNeg(0.0f), 1.0f);
  EXPECT_GT(sync_internal::KernelExpNeg(std::numeric_limits<float>::infinity()), 0.0f);
  EXPECT_LT(sync_internal::KernelExpNeg(std::numeric_limits<float>::infinity()), 1e-37f);
  EXPECT_LT(sync_internal::KernelExpNeg(std::nanf("")), 1e-37f);
}

TEST(ClimbingTest, BaumEagonStepKeepsMassAndIgnoresZeroGradient) {
  std::vector<double> x = {0.2, 0.3, 0.5};
  const std::vector<double> gradient = {1.0, 2.0, 0.5};
  ASSERT_TRUE(sync_internal::BaumEagonStep(x, gradient, 2.0));
  // x_a g_a / sum_b x_b g_b times the mass: (0.2, 0.6, 0.25) / 1.05 * 2.
  EXPECT_NEAR(x[0], 0.4 / 1.05, 1e-15);
  EXPECT_NEAR(x[1], 1.2 / 1.05, 1e-15);
  EXPECT_NEAR(x[2], 0.5 / 1.05, 1e-15);
  std::vector<double> y = {0.5, 0.5};
  const std::vector<double> zero = {0.0, 0.0};
  EXPECT_FALSE(sync_internal::BaumEagonStep(y, zero, 1.0));
  EXPECT_EQ(y, (std::vector<double>{0.5, 0.5}));
}

// The key property of the climbing method: F never decreases, on random instances, for
// the plain simultaneous update (active_threshold = 0) and with active-set pruning.
TEST(SharpenTest, ObjectiveTraceNeverDecreases) {
  std::mt19937 rng(3);
  int rejected = 0;
  int rejected_accelerations = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Shape source = PointShape(RandomPoints(30, rng));
    const Shape target = PointShape(RandomPoints(35, rng));
    const double sigma = 0.05 + 0.03 * (trial % 4);
    const SharpeningContext context = ContextFor(source, target, sigma, 6, 8);
    const SoftMap c = RandomSoftMap(30, 35, 6, trial % 3 == 0, rng);
    // The plain climb, the default acceleration and one so strong (exponent 16) that
    // some of its steps must be undone.
    for (const double exponent : {1.0, 4.0, 16.0}) {
      SharpeningOptions options;
      options.max_iterations = 60;
      options.relative_tolerance = 0.0;
      options.climb_exponent = exponent;
      // No, mild and default active-set pruning, and a pruning so aggressive (every
      // flow under 60% of its simplex) that some steps must be rejected.
      const double thresholds[] = {0.0, 1e-3, 1e-2, 0.6};
      options.active_threshold = thresholds[trial % 4];
      options.start = trial < 6 ? SharpeningStart::kUniform : SharpeningStart::kSelfLoop;
      SharpeningSummary summary;
      ASSERT_TRUE(Sharpen(c, context, options, &summary).ok());
      ASSERT_EQ(summary.objective_trace.size(), summary.iterations + 1u);
      for (size_t i = 1; i < summary.objective_trace.size(); ++i) {
        EXPECT_GE(summary.objective_trace[i],
                  summary.objective_trace[i - 1] * (1.0 - 1e-13))
            << "trial " << trial << " exponent " << exponent << " step " << i;
      }
      EXPECT_GE(summary.final_objective, summary.initial_objective);
      EXPECT_GT(summary.final_objective, summary.initial_objective * 1.01)
          << "the climb should make real progress, trial " << trial;
      if (options.active_threshold == 0.0) {
        EXPECT_EQ(summary.rejected_prunings, 0);
      }
      if (exponent == 1.0) {
        EXPECT_EQ(summary.rejected_accelerations, 0);
        rejected += summary.rejected_prunings;
      }
      EXPECT_LE(summary.rejected_accelerations, 1);
      if (exponent == 16.0) rejected_accelerations += summary.rejected_accelerations;
    }
  }
  EXPECT_GT(rejected, 0) << "the pruning's rejection path was not exercised";
  EXPECT_GT(rejected_accelerations, 0)
      << "the acceleration's rejection path was not exercised";
}

// Row sums (eq 5), non-negativity, and the support of S(C)(s, .) inside the 1-ring of
// the support of C(s, .), checked with a kNN graph recomputed here.
TEST(SharpenTest, PreservesRowMassAndStaysInTheOneRing) {
  std::mt19937 rng(5);
  const Shape source = PointShape(RandomPoints(40, rng));
  const Shape target = PointShape(RandomPoints(45, rng));
  const int target_k = 5;
  const SharpeningContext context = ContextFor(source, target, 0.08, 6, target_k);
  Eigen::MatrixXd dense = Eigen::MatrixXd(RandomSoftMap(40, 45, 4, true, rng));
  dense.row(7) *= 3.5;  // rows need not sum to 1 (eq 1 scales them by weights)
  const SoftMap c = dense.sparseView();
  SharpeningSummary summary;
  absl::StatusOr<SoftMap> result = Sharpen(c, context, SharpeningOptions(), &summary);
  ASSERT_TRUE(result.ok()) << result.status();
  const SoftMap& sharp = *result;
  ASSERT_EQ(sharp.rows(), 40);
  ASSERT_EQ(sharp.cols(), 45);
  const auto knn = BruteKnn(target.distances, target_k);
  const Eigen::MatrixXd out(sharp);
  for (int s = 0; s < 40; ++s) {
    EXPECT_NEAR(out.row(s).sum(), dense.row(s).sum(), 1e-12) << "row " << s;
    std::set<int> ring;
    for (int t = 0; t < 45; ++t) {
      if (dense(s, t) == 0.0) continue;
      ring.insert(t);
      ring.insert(knn[t].begin(), knn[t].end());
    }
    for (int t = 0; t < 45; ++t) {
      EXPECT_GE(out(s, t), 0.0);
      if (out(s, t) != 0.0) {
        EXPECT_TRUE(ring.count(t)) << "row " << s << " col " << t;
      }
    }
    if (dense.row(s).sum() == 0.0) {
      EXPECT_EQ(out.row(s).sum(), 0.0);
    }
  }
  EXPECT_LT(summary.pruned_mass, 1e-3 * dense.sum());
}

// Sharpen(C) must be the same whatever the number of threads (Jacobi update, rows
// summed in a fixed order). Large enough for the evaluation to run in parallel.
TEST(SharpenTest, ResultDoesNotDependOnThreads) {
  std::mt19937 rng(9);
  const Shape source = PointShape(RandomPoints(300, rng));
  const Shape target = PointShape(RandomPoints(300, rng));
  const SharpeningContext context = ContextFor(source, target, 0.05, 6, 10);
  const SoftMap c = RandomSoftMap(300, 300, 8, false, rng);
  SharpeningOptions one;
  one.num_threads = 1;
  one.max_iterations = 10;
  SharpeningOptions two = one;
  two.num_threads = 2;
  SharpeningSummary a, b;
  const Eigen::MatrixXd x(SharpenOrDie(c, context, one, &a));
  const Eigen::MatrixXd y(SharpenOrDie(c, context, two, &b));
  EXPECT_EQ(a.objective_trace, b.objective_trace);
  EXPECT_EQ((x - y).cwiseAbs().maxCoeff(), 0.0);
}

// F is affine in every simplex, so its maximum over the feasible set is attained at a
// vertex (every (s,t) sends all its mass to one t' of its 1-ring). Enumerate them all.
struct VertexSearch {
  double best = 0.0;
  int64_t vertices = 0;
};

VertexSearch BestVertex(const SoftMap& c, const Shape& source, const Shape& target,
                        int source_k, int target_k, double sigma) {
  const auto knn = BruteKnn(target.distances, target_k);
  const auto source_knn = BruteKnn(source.distances, source_k);
  const int ms = static_cast<int>(c.rows());
  const int mt = static_cast<int>(c.cols());
  // kernel[((s * ms + s2) * mt + t) * mt + t2] for the directed edges (s, s2) of A_S.
  std::vector<double> kernel(static_cast<size_t>(ms) * ms * mt * mt, 0.0);
  for (int s = 0; s < ms; ++s) {
    for (int s2 : source_knn[s]) {
      for (int t = 0; t < mt; ++t) {
        for (int t2 = 0; t2 < mt; ++t2) {
          const double x = static_cast<double>(source.distances(s, s2)) -
                           static_cast<double>(target.distances(t, t2));
          kernel[((s * ms + s2) * mt + t) * mt + t2] =
              std::exp(-x * x / (2.0 * sigma * sigma));
        }
      }
    }
  }
  struct Group {
    int s, t;
    double mass;
    std::vector<int> ring;
  };
  std::vector<Group> groups;
  for (int s = 0; s < ms; ++s) {
    for (SoftMap::InnerIterator it(c, s); it; ++it) {
      Group g{s, static_cast<int>(it.col()), it.value(), {static_cast<int>(it.col())}};
      g.ring.insert(g.ring.end(), knn[g.t].begin(), knn[g.t].end());
      groups.push_back(g);
    }
  }
  VertexSearch result;
  std::vector<int> choice(groups.size(), 0);
  Eigen::MatrixXd chat(ms, mt);
  while (true) {
    chat.setZero();
    for (size_t i = 0; i < groups.size(); ++i) {
      chat(groups[i].s, groups[i].ring[choice[i]]) += groups[i].mass;
    }
    double f = 0.0;
    for (int s = 0; s < ms; ++s) {
      for (int s2 : source_knn[s]) {
        for (int t = 0; t < mt; ++t) {
          if (chat(s, t) == 0.0) continue;
          for (int t2 = 0; t2 < mt; ++t2) {
            f += chat(s, t) * kernel[((s * ms + s2) * mt + t) * mt + t2] * chat(s2, t2);
          }
        }
      }
    }
    result.best = std::max(result.best, f);
    ++result.vertices;
    size_t i = 0;
    while (i < groups.size() && ++choice[i] == static_cast<int>(groups[i].ring.size())) {
      choice[i++] = 0;
    }
    if (i == groups.size()) break;
  }
  return result;
}

// A designed instance with a clear optimum: the same 5 points on a line, every row
// blurred over {s, s+1}. The identity (and the mirror image) reach the upper bound
// F = number of directed edges (every kernel value 1, all mass at one point).
TEST(SharpenTest, ReachesTheGlobalMaximumOnADesignedInstance) {
  const Shape line = PointShape(LinePoints(5));
  const double sigma = 0.4;
  const SharpeningContext context = ContextFor(line, line, sigma, 2, 2);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(5, 5);
  for (int s = 0; s < 5; ++s) {
    dense(s, s) = 0.6;
    dense(s, s == 4 ? 3 : s + 1) = 0.4;
  }
  const SoftMap c = dense.sparseView();
  const VertexSearch search = BestVertex(c, line, line, 2, 2, sigma);
  EXPECT_EQ(search.vertices, 59049);  // 3^10: ten simplices of three flows
  EXPECT_NEAR(search.best, 10.0, 1e-12);
  SharpeningOptions options;
  options.source_neighbors = 2;
  options.target_neighbors = 2;
  options.max_iterations = 200;
  options.relative_tolerance = 1e-10;
  SharpeningSummary summary;
  const SoftMap sharp = SharpenOrDie(c, context, options, &summary);
  EXPECT_GE(summary.final_objective, 0.999 * search.best);
  EXPECT_LE(summary.final_objective, search.best * (1.0 + 1e-6));
  const Eigen::MatrixXd out(sharp);
  for (int s = 0; s < 5; ++s) {
    Eigen::Index peak;
    out.row(s).maxCoeff(&peak);
    EXPECT_EQ(peak, s) << "row " << s;
    EXPECT_GT(out(s, s), 0.99);
  }
}

// Random tiny instances: the climb (a local method) never beats the best vertex (a
// check of the vertex argument and of F) and usually reaches it. Variants: the uniform
// or the default start (half the mass on the self loop), each with the plain climb
// (exponent 1) and the default accelerated one. Measured on these 20 seeds (reached
// the best vertex within 0.1% / worst ratio / mean ratio): uniform plain 12 / 0.74 /
// 0.976, uniform accelerated 10 / 0.74 / 0.968, default plain 7 / 0.75 / 0.946, default
// accelerated 7 / 0.75 / 0.944. On these random, geometry-free maps spreading everything
// helps; on the realistic maps of the benchmark the default start is better (see
// SharpeningStart). Asserted with some margin below the measured figures.
TEST(SharpenTest, ComparesWithExhaustiveSearchOnRandomTinyInstances) {
  std::mt19937 rng(21);
  const int trials = 20;
  constexpr int kVariants = 4;  // {uniform, default start} x {plain, accelerated}
  int at_global[kVariants] = {};
  double worst_ratio[kVariants] = {1.0, 1.0, 1.0, 1.0};
  double mean_ratio[kVariants] = {};
  for (int trial = 0; trial < trials; ++trial) {
    const Shape source = PointShape(RandomPoints(5, rng));
    const Shape target = PointShape(RandomPoints(5, rng));
    const double sigma = 0.1 + 0.05 * (trial % 3);
    const SharpeningContext context = ContextFor(source, target, sigma, 2, 2);
    const SoftMap c = RandomSoftMap(5, 5, 2, false, rng);
    const VertexSearch search = BestVertex(c, source, target, 2, 2, sigma);
    for (int variant = 0; variant < kVariants; ++variant) {
      SharpeningOptions options;
      options.source_neighbors = 2;
      options.target_neighbors = 2;
      options.max_iterations = 300;
      options.relative_tolerance = 1e-12;
      if (variant < 2) options.start = SharpeningStart::kUniform;
      if (variant % 2 == 0) options.climb_exponent = 1.0;
      SharpeningSummary summary;
      ASSERT_TRUE(Sharpen(c, context, options, &summary).ok());
      // 1e-6: the climb's kernel is single precision, the search's double.
      EXPECT_LE(summary.final_objective, search.best * (1.0 + 1e-6))
          << "trial " << trial << " variant " << variant;
      const double ratio = summary.final_objective / search.best;
      worst_ratio[variant] = std::min(worst_ratio[variant], ratio);
      mean_ratio[variant] += ratio / trials;
      if (ratio > 1.0 - 1e-3) ++at_global[variant];
    }
  }
  EXPECT_GE(at_global[0], 10);
  EXPECT_GE(worst_ratio[0], 0.7);
  EXPECT_GE(mean_ratio[0], 0.95);
  EXPECT_GE(at_global[1], 8);
  EXPECT_GE(worst_ratio[1], 0.7);
  EXPECT_GE(mean_ratio[1], 0.94);
  for (int v = 2; v < kVariants; ++v) {
    EXPECT_GE(at_global[v], 5);
    EXPECT_GE(worst_ratio[v], 0.7);
    EXPECT_GE(mean_ratio[v], 0.92);
  }
  RecordProperty("uniform_at_global", at_global[0]);
  RecordProperty("default_at_global", at_global[3]);
}

// A blurred identity on 64 points along a circle gets sharper and keeps its peaks.
TEST(SharpenTest, SharpensABlurredIdentityOnACircle) {
  const int m = 64;
  const Shape circle = PointShape(CirclePoints(m));
  const double sigma = 0.05 * circle.max_distance;
  const SharpeningContext context = ContextFor(circle, circle, sigma, 6, 18);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> noise(0.8, 1.2);
  const double blur[] = {0.1, 0.2, 0.4, 0.2, 0.1};
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(m, m);
  for (int s = 0; s < m; ++s) {
    for (int i = -2; i <= 2; ++i) dense(s, (s + i + m) % m) = blur[i + 2] * noise(rng);
    dense.row(s) /= dense.row(s).sum();
  }
  const SoftMap c = dense.sparseView();
  SharpeningSummary summary;
  const Eigen::MatrixXd out(SharpenOrDie(c, context, SharpeningOptions(), &summary));
  EXPECT_NEAR(summary.mean_row_nonzeros_before, 5.0, 1e-12);
  EXPECT_LT(summary.mean_row_nonzeros_after, summary.mean_row_nonzeros_before);
  EXPECT_GT(summary.final_objective, summary.input_objective);
  for (int s = 0; s < m; ++s) {
    Eigen::Index peak;
    const double top = out.row(s).maxCoeff(&peak);
    EXPECT_EQ(peak, s) << "row " << s;
    EXPECT_GT(top, dense.row(s).maxCoeff()) << "row " << s;
  }
  RecordProperty("nonzeros_after", std::to_string(summary.mean_row_nonzeros_after));
}

// A correct point map (the identity of a circle) is already as sharp and consistent as
// it gets: it comes back unchanged, and F never ends below F(C).
TEST(SharpenTest, KeepsACorrectPointMap) {
  const Shape circle = PointShape(CirclePoints(48));
  const SharpeningContext context =
      ContextFor(circle, circle, 0.05 * circle.max_distance, 6, 18);
  const SoftMap identity = Eigen::MatrixXd::Identity(48, 48).sparseView();
  SharpeningSummary summary;
  const Eigen::MatrixXd out(
      SharpenOrDie(identity, context, SharpeningOptions(), &summary));
  for (int s = 0; s < 48; ++s) {
    Eigen::Index peak;
    EXPECT_GT(out.row(s).maxCoeff(&peak), 0.99);
    EXPECT_EQ(peak, s);
  }
  EXPECT_GE(SharpeningObjective(SoftMap(out.sparseView()), context),
            summary.input_objective * (1.0 - 1e-12));
  SharpeningOptions no_guard;
  no_guard.keep_better_input = false;
  SharpeningSummary unguarded;
  ASSERT_TRUE(Sharpen(identity, context, no_guard, &unguarded).ok());
  EXPECT_FALSE(unguarded.returned_input);
  RecordProperty("unguarded_ratio",
                 std::to_string(unguarded.pruned_objective / unguarded.input_objective));
}

// Rows whose source neighbours all lack mass do not enter F: they come back as they
// are instead of being spread by the start (a partial map, e.g. a few landmarks).
TEST(SharpenTest, IsolatedRowsAreReturnedAsTheyAre) {
  const Shape circle = PointShape(CirclePoints(40));
  const SharpeningContext context = ContextFor(circle, circle, 0.1, 3, 6);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(40, 40);
  dense(0, 0) = 0.7;
  dense(0, 1) = 0.3;
  dense(20, 25) = 1.0;
  SharpeningOptions options;
  options.keep_better_input = false;  // F(C) = 0: make sure the climb itself keeps them
  SharpeningSummary summary;
  const Eigen::MatrixXd out(
      SharpenOrDie(SoftMap(dense.sparseView()), context, options, &summary));
  EXPECT_EQ(out, dense);
  EXPECT_EQ(summary.final_objective, 0.0);
}

TEST(SharpenTest, EmptyMapStaysEmpty) {
  const Shape circle = PointShape(CirclePoints(10));
  const SharpeningContext context = ContextFor(circle, circle, 0.1, 3, 4);
  const SoftMap empty(10, 10);
  SharpeningSummary summary;
  const SoftMap out = SharpenOrDie(empty, context, SharpeningOptions(), &summary);
  EXPECT_EQ(out.nonZeros(), 0);
  EXPECT_EQ(summary.final_objective, 0.0);
}

TEST(SharpenTest, RejectsInvalidInputOrOptions) {
  const Shape circle = PointShape(CirclePoints(8));
  const SharpeningContext context = ContextFor(circle, circle, 0.1, 3, 4);
  const SoftMap identity = Eigen::MatrixXd::Identity(8, 8).sparseView();
  SharpeningSummary summary;

  // A failed call leaves a summary that describes no run, even when it held one.
  ASSERT_TRUE(Sharpen(identity, context, SharpeningOptions(), &summary).ok());
  ASSERT_FALSE(summary.objective_trace.empty());
  const SoftMap wrong_size(7, 8);
  absl::StatusOr<SoftMap> out =
      Sharpen(wrong_size, context, SharpeningOptions(), &summary);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(out.status().message(), HasSubstr("7 x 8"));
  EXPECT_TRUE(summary.objective_trace.empty());
  EXPECT_EQ(summary.iterations, 0);

  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(8, 8);
  dense(2, 3) = -0.5;
  const SoftMap negative = dense.sparseView();
  out = Sharpen(negative, context, SharpeningOptions(), &summary);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(out.status().message(), HasSubstr("(2, 3)"));
  EXPECT_TRUE(std::isnan(SharpeningObjective(negative, context)));

  dense(2, 3) = std::nan("");
  out = Sharpen(SoftMap(dense.sparseView()), context, SharpeningOptions());
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);

  SharpeningContext no_sigma = context;
  no_sigma.sigma = 0.0;
  out = Sharpen(identity, no_sigma, SharpeningOptions(), &summary);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);

  SharpeningOptions bad_options;
  bad_options.climb_exponent = 0.5;
  out = Sharpen(identity, context, bad_options);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);

  SharpeningContext no_graph = context;
  no_graph.target_knn = KnnGraph();
  EXPECT_FALSE(ValidateSharpeningInput(
                   SoftMap(Eigen::MatrixXd::Identity(8, 8).sparseView()), no_graph)
                   .ok());

  SharpeningContext null_shape;
  EXPECT_FALSE(ValidateSharpeningInput(wrong_size, null_shape).ok());

  EXPECT_FALSE(MakeSharpeningContext(circle, circle, -1.0, SharpeningOptions()).ok());
  Shape broken = circle;
  broken.distances.resize(3, 3);
  EXPECT_FALSE(MakeSharpeningContext(broken, circle, 0.1, SharpeningOptions()).ok());
}

}  // namespace
}  // namespace cmaps
