// Tests of the joint point-to-point map optimisation (Sec. 4, eqs 8-13). The objective
// is checked against a plain evaluation of eqs 10-12 over dense matrices
// (joint_test_instances.h), the solver against exhaustive search and ground truth.
#include "cmaps/sync/joint_optimization.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

#include "sync/internal/joint_candidates.h"
#include "sync/internal/joint_problem.h"
#include "testing/joint_instances.h"

namespace cmaps {
namespace {

using test::BruteForce;
using test::Dense;
using test::DenseFromMaps;
using test::ExpectTermsNear;
using test::Instance;
using test::RandomInstance;
using test::SampleCounts;
using test::ShapeFromPoints;
using test::SoftFromTriplets;

// The solver's own problem for `in` (candidates from C, fallbacks included).
struct BuiltProblem {
  sync_internal::JointProblemSetup setup;
  std::vector<sync_internal::JointCandidates> xc, yc;
  std::unique_ptr<sync_internal::JointProblem> problem;
};

std::unique_ptr<BuiltProblem> Build(const Instance& in,
                                    const JointOptimizationOptions& o) {
  auto built = std::make_unique<BuiltProblem>();
  const int n = static_cast<int>(in.shapes.size());
  built->setup.initial = &in.graph;
  built->setup.shapes = in.shapes;
  built->setup.base = in.base;
  built->setup.radius = o.alignment_radius_sigmas * in.sigma;
  built->setup.lambda = o.lambda;
  built->setup.mu = o.mu;
  built->setup.neighbors = o.neighbors;
  built->setup.normalize_regularization = o.normalize_regularization;
  built->xc.resize(n);
  built->yc.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    built->xc[i] = sync_internal::SelectJointCandidates(
        in.soft[i], in.shapes[in.base].distances, o.delta, o.fallback_candidates,
        o.max_candidates, nullptr);
    const SoftMap t = in.soft[i].transpose();
    built->yc[i] = sync_internal::SelectJointCandidates(t, in.shapes[i].distances,
                                                        o.delta, o.fallback_candidates,
                                                        o.max_candidates, nullptr);
  }
  built->problem =
      std::make_unique<sync_internal::JointProblem>(built->setup, built->xc, built->yc);
  return built;
}

// Dense X, Y holding a relaxed solution x of `problem`.
void DenseFromSlots(const Instance& in, const sync_internal::JointProblem& problem,
                    const std::vector<double>& x, Dense* xd, Dense* yd) {
  BaseMaps empty;
  empty.x.assign(in.shapes.size(), {});
  empty.y.assign(in.shapes.size(), {});
  for (size_t i = 0; i < in.shapes.size(); ++i) {
    if (static_cast<int>(i) == in.base) continue;
    empty.x[i].assign(in.shapes[in.base].num_samples(), kUnmapped);
    empty.y[i].assign(in.shapes[i].num_samples(), kUnmapped);
  }
  DenseFromMaps(in, empty, xd, yd);
  for (int r = 0; r < problem.num_rows(); ++r) {
    const int i = problem.row_shape(r);
    for (int a = problem.row_begin(r); a < problem.row_end(r); ++a) {
      if (problem.row_kind(r) == sync_internal::RowKind::kX) {
        (*xd)[i](problem.row_point(r), problem.label(a)) += x[a];
      } else {
        (*yd)[i](problem.row_point(r), problem.label(a)) += x[a];
      }
    }
  }
}

std::vector<double> RandomRelaxed(const sync_internal::JointProblem& problem,
                                  std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.01, 1.0);
  std::vector<double> x(problem.num_slots());
  for (int r = 0; r < problem.num_rows(); ++r) {
    double sum = 0.0;
    for (int a = problem.row_begin(r); a < problem.row_end(r); ++a)
      sum += x[a] = unit(rng);
    for (int a = problem.row_begin(r); a < problem.row_end(r); ++a) x[a] /= sum;
  }
  return x;
}

TEST(JointOptimizationOptionsTest, DefaultsValidateAndBadValuesDoNot) {
  EXPECT_TRUE(JointOptimizationOptions().Validate().ok());
  const auto bad = [](auto edit) {
    JointOptimizationOptions o;
    edit(o);
    return !o.Validate().ok();
  };
  EXPECT_TRUE(bad([](auto& o) { o.lambda = -1; }));
  EXPECT_TRUE(bad([](auto& o) { o.mu = std::nan(""); }));
  EXPECT_TRUE(bad([](auto& o) { o.delta = 1.0; }));
  EXPECT_TRUE(bad([](auto& o) { o.alignment_radius_sigmas = -0.5; }));
  EXPECT_TRUE(bad([](auto& o) { o.neighbors = 0; }));
  EXPECT_TRUE(bad([](auto& o) { o.max_iterations = -1; }));
  EXPECT_TRUE(bad([](auto& o) { o.fallback_candidates = 0; }));
  EXPECT_TRUE(bad([](auto& o) { o.max_candidates = 2; }));  // below fallback (3)
  EXPECT_TRUE(bad([](auto& o) { o.max_icm_sweeps = -2; }));
}

TEST(JointObjectiveTest, RelaxedObjectiveAndGradientMatchBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const Instance in = RandomInstance(rng, 2 + trial % 3, 4, 9, 0.6);
    JointOptimizationOptions o;
    o.neighbors = 1 + trial % 4;
    o.normalize_regularization = trial % 2 == 0;
    const auto built = Build(in, o);
    const sync_internal::JointProblem& problem = *built->problem;
    const std::vector<double> x = RandomRelaxed(problem, rng);
    Dense xd, yd;
    DenseFromSlots(in, problem, x, &xd, &yd);
    const JointObjectiveTerms expected = BruteForce(in, xd, yd, o);
    ExpectTermsNear(problem.Evaluate(x), expected);
    std::vector<double> gradient(problem.num_slots());
    problem.Gradient(x, gradient);
    EXPECT_NEAR(problem.ObjectiveFromGradient(x, gradient), expected.total,
                1e-9 * std::max(1.0, expected.total));
    // F is quadratic, so a central difference of the brute force is exact.
    for (int a = 0; a < problem.num_slots(); a += 1 + problem.num_slots() / 25) {
      const double h = 0.125;
      std::vector<double> plus = x, minus = x;
      plus[a] += h;
      minus[a] -= h;
      Dense xp, yp, xm, ym;
      DenseFromSlots(in, problem, plus, &xp, &yp);
      DenseFromSlots(in, problem, minus, &xm, &ym);
      const double fd =
          (BruteForce(in, xp, yp, o).total - BruteForce(in, xm, ym, o).total) / (2 * h);
      EXPECT_NEAR(gradient[a], fd, 1e-8 * std::max(1.0, std::abs(fd))) << "slot " << a;
    }
  }
}

TEST(JointObjectiveTest, DiscreteObjectiveOfPartialMapsMatchesBruteForce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Instance in = RandomInstance(rng, 2 + trial % 4, 3, 10, 0.5);
    BaseMaps maps;
    maps.base = in.base;
    const int n = static_cast<int>(in.shapes.size());
    const int mb = in.shapes[in.base].num_samples();
    maps.x.resize(n);
    maps.y.resize(n);
    for (int i = 0; i < n; ++i) {
      if (i == in.base) continue;
      const int mi = in.shapes[i].num_samples();
      for (int s = 0; s < mb; ++s) {
        maps.x[i].push_back(rng() % 7 == 0 ? kUnmapped : static_cast<int>(rng() % mi));
      }
      for (int t = 0; t < mi; ++t) {
        maps.y[i].push_back(rng() % 7 == 0 ? kUnmapped : static_cast<int>(rng() % mb));
      }
    }
    JointOptimizationOptions o;
    o.lambda = 3.0;
    o.mu = 0.5 + trial;
    const auto terms = EvaluateJointObjective(in.graph, in.shapes, maps, in.sigma, o);
    ASSERT_TRUE(terms.ok()) << terms.status();
    Dense xd, yd;
    DenseFromMaps(in, maps, &xd, &yd);
    ExpectTermsNear(*terms, BruteForce(in, xd, yd, o));
  }
}

TEST(JointOptimizationTest, ClimbingIsMonotoneAndSummaryIsExact) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    const Instance in = RandomInstance(rng, 4, 20, 30, 0.5);
    JointOptimizationOptions o;
    o.relative_tolerance = 0.0;  // run all iterations
    JointOptimizationSummary summary;
    const auto maps =
        OptimizeJointMaps(in.graph, in.shapes, in.base, in.soft, in.sigma, o, &summary);
    ASSERT_TRUE(maps.ok()) << maps.status();
    ASSERT_EQ(summary.iterations, o.max_iterations);
    ASSERT_EQ(summary.objective_trace.size(), o.max_iterations + 1u);
    for (size_t k = 1; k < summary.objective_trace.size(); ++k) {
      EXPECT_GE(summary.objective_trace[k], summary.objective_trace[k - 1] * (1 - 1e-12))
          << "iteration " << k;
    }
    EXPECT_GT(summary.relaxed_final, summary.relaxed_initial);
    EXPECT_GE(summary.final_terms.total, summary.rounded.total);
    Dense xd, yd;
    DenseFromMaps(in, *maps, &xd, &yd);
    ExpectTermsNear(summary.final_terms, BruteForce(in, xd, yd, o));
    for (int i = 0; i < 4; ++i) {
      if (i == in.base) continue;
      for (const int t : maps->x[i]) EXPECT_NE(t, kUnmapped);
      for (const int s : maps->y[i]) EXPECT_NE(s, kUnmapped);
    }
  }
}

// A tiny instance with a complete model graph whose candidate sets are plain: every row
// of C has 2-3 entries above delta, every column at least one (no fallback involved).
Instance TinyInstance(std::mt19937& rng, int n, int m, double max_configurations) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (true) {
    Instance in;
    for (int i = 0; i < n; ++i) {
      std::vector<Eigen::Vector2d> points(m);
      for (auto& p : points) p = {unit(rng), unit(rng)};
      in.shapes.push_back(ShapeFromPoints(points));
    }
    in.base = static_cast<int>(rng() % n);
    in.graph = ModelGraph(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        InitialMap map{i, j, 0.2 + unit(rng), {}};
        for (int s = 0; s < m; ++s) map.map.push_back(static_cast<int>(rng() % m));
        EXPECT_TRUE(in.graph.AddMap(std::move(map), SampleCounts(in.shapes)).ok());
      }
    }
    in.soft.resize(n);
    double configurations = 1.0;
    bool covered = true;
    for (int i = 0; i < n; ++i) {
      if (i == in.base) continue;
      std::vector<Eigen::Triplet<double>> triplets;
      std::vector<int> column(m, 0);
      for (int s = 0; s < m; ++s) {
        std::vector<int> labels(m);
        std::iota(labels.begin(), labels.end(), 0);
        std::shuffle(labels.begin(), labels.end(), rng);
        const int k = 2 + static_cast<int>(rng() % 2);
        std::vector<double> w(k);
        for (double& v : w) v = 0.3 + unit(rng);
        const double sum = std::accumulate(w.begin(), w.end(), 0.0);
        for (int c = 0; c < k; ++c) {
          triplets.emplace_back(s, labels[c], w[c] / sum);
          ++column[labels[c]];
        }
        configurations *= k;
      }
      for (const int c : column) {
        covered = covered && c > 0;
        configurations *= std::max(c, 1);
      }
      in.soft[i] = SoftFromTriplets(m, m, triplets);
    }
    in.sigma = 0.05 + 0.15 * unit(rng);
    if (covered && configurations <= max_configurations) return in;
  }
}

// The exhaustive optimum of eq 13 over the candidate sets of eq 8.
double ExhaustiveOptimum(const Instance& in, const JointOptimizationOptions& o) {
  struct Row {
    bool is_x;
    int shape, point;
    std::vector<int> labels;
  };
  std::vector<Row> rows;
  const int n = static_cast<int>(in.shapes.size());
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    const Eigen::MatrixXd c(in.soft[i]);
    for (int s = 0; s < c.rows(); ++s) {
      Row row{true, i, s, {}};
      for (int t = 0; t < c.cols(); ++t) {
        if (c(s, t) > o.delta) row.labels.push_back(t);
      }
      rows.push_back(row);
    }
    for (int t = 0; t < c.cols(); ++t) {
      Row row{false, i, t, {}};
      for (int s = 0; s < c.rows(); ++s) {
        if (c(s, t) > o.delta) row.labels.push_back(s);
      }
      rows.push_back(row);
    }
  }
  std::vector<int> choice(rows.size(), 0);
  double best = -1.0;
  BaseMaps maps;
  maps.base = in.base;
  maps.x.resize(n);
  maps.y.resize(n);
  while (true) {
    for (size_t r = 0; r < rows.size(); ++r) {
      PointMap& map = rows[r].is_x ? maps.x[rows[r].shape] : maps.y[rows[r].shape];
      map.resize(in.shapes[rows[r].is_x ? in.base : rows[r].shape].num_samples());
      map[rows[r].point] = rows[r].labels[choice[r]];
    }
    Dense xd, yd;
    DenseFromMaps(in, maps, &xd, &yd);
    best = std::max(best, BruteForce(in, xd, yd, o).total);
    size_t r = 0;
    while (r < rows.size() && ++choice[r] == static_cast<int>(rows[r].labels.size())) {
      choice[r++] = 0;
    }
    if (r == rows.size()) return best;
  }
}

TEST(JointOptimizationTest, ComparesWithExhaustiveSearchOnTinyInstances) {
  std::mt19937 rng(2024);
  const int kTrials = 40;
  int optimal = 0, optimal_rounded = 0;
  double worst_ratio = 1.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const bool three = trial % 2 == 1;
    const Instance in = TinyInstance(rng, three ? 3 : 2, three ? 3 : 4, 2e4);
    JointOptimizationOptions o;
    o.lambda = 1.0 + trial % 5;  // vary the balance of the terms
    o.mu = 0.5 * (trial % 7);
    o.neighbors = 2;
    const double best = ExhaustiveOptimum(in, o);
    double found[2];
    for (const int sweeps : {0, 10}) {
      o.max_icm_sweeps = sweeps;
      const auto maps =
          OptimizeJointMaps(in.graph, in.shapes, in.base, in.soft, in.sigma, o);
      ASSERT_TRUE(maps.ok()) << maps.status();
      Dense xd, yd;
      DenseFromMaps(in, *maps, &xd, &yd);
      found[sweeps > 0] = BruteForce(in, xd, yd, o).total;
      EXPECT_LE(found[sweeps > 0], best + 1e-9);
    }
    EXPECT_GE(found[1], found[0] - 1e-12);  // ICM never loses
    optimal += found[1] >= best - 1e-9;
    optimal_rounded += found[0] >= best - 1e-9;
    worst_ratio = std::min(worst_ratio, found[1] / best);
  }
  // Measured (seed 2024): rounding alone reaches the optimum on 25/40 instances,
  // rounding + ICM on 28/40, and never below 0.886 of it. Without climbing (rounding
  // C itself) + ICM: 18/40. The bounds leave a little room for platform rounding.
  std::printf(
      "exhaustive: rounded optimal %d/%d, rounded+ICM optimal %d/%d, worst "
      "ratio %.4f\n",
      optimal_rounded, kTrials, optimal, kTrials, worst_ratio);
  EXPECT_GE(optimal, 26);
  EXPECT_GE(optimal, optimal_rounded);
  EXPECT_GE(worst_ratio, 0.85);
}

// Shapes that are permuted copies of one jittered grid (exact isometries), exact initial
// maps, and soft maps holding the true image (0.6) blurred onto its two nearest samples
// (0.2 each), with r = 2 sigma below the grid spacing: the ground truth is then the
// unique maximiser of every term.
TEST(JointOptimizationTest, RecoversGroundTruthFromExactMaps) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  std::vector<Eigen::Vector2d> grid;
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 5; ++b)
      grid.emplace_back(0.25 * a + jitter(rng), 0.25 * b + jitter(rng));
  }
  const int m = static_cast<int>(grid.size());
  const int n = 5;
  Instance in;
  in.base = 2;
  in.sigma = 0.03;
  std::vector<std::vector<int>> perm(n);  // sample k of shape i is grid[perm[i][k]]
  std::vector<std::vector<int>> inverse(n, std::vector<int>(m));
  for (int i = 0; i < n; ++i) {
    perm[i].resize(m);
    std::iota(perm[i].begin(), perm[i].end(), 0);
    std::shuffle(perm[i].begin(), perm[i].end(), rng);
    std::vector<Eigen::Vector2d> points(m);
    for (int k = 0; k < m; ++k) {
      points[k] = grid[perm[i][k]];
      inverse[i][perm[i][k]] = k;
    }
    in.shapes.push_back(ShapeFromPoints(points));
  }
  const auto truth = [&](int i, int j) {
    PointMap map(m);
    for (int k = 0; k < m; ++k) map[k] = inverse[j][perm[i][k]];
    return map;
  };
  in.graph = ModelGraph(n);
  for (int i = 0; i < n; ++i) {
    for (const int j : {(i + 1) % n, (i + n - 1) % n}) {
      ASSERT_TRUE(
          in.graph.AddMap({i, j, 1.0, truth(i, j)}, SampleCounts(in.shapes)).ok());
    }
  }
  ASSERT_TRUE(
      in.graph.AddMap({in.base, 0, 0.5, truth(in.base, 0)}, SampleCounts(in.shapes))
          .ok());
  in.soft.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    const PointMap t = truth(in.base, i);
    std::vector<Eigen::Triplet<double>> triplets;
    for (int s = 0; s < m; ++s) {
      triplets.emplace_back(s, t[s], 0.6);
      std::vector<int> order(m);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        return in.shapes[i].distances(t[s], a) < in.shapes[i].distances(t[s], b);
      });
      triplets.emplace_back(s, order[1], 0.2);
      triplets.emplace_back(s, order[2], 0.2);
    }
    in.soft[i] = SoftFromTriplets(m, m, triplets);
  }
  JointOptimizationSummary summary;
  const auto maps = OptimizeJointMaps(in.graph, in.shapes, in.base, in.soft, in.sigma,
                                      JointOptimizationOptions(), &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    EXPECT_EQ(maps->x[i], truth(in.base, i)) << "X to shape " << i;
    EXPECT_EQ(maps->y[i], truth(i, in.base)) << "Y from shape " << i;
  }
  // Every term at its maximum: each X row aligned with every initial map it meets.
  EXPECT_NEAR(summary.final_terms.neighbors, n - 1.0, 1e-9);
  EXPECT_NEAR(summary.final_terms.regularization, n - 1.0, 1e-9);
  EXPECT_EQ(summary.x_rows_without_candidates() + summary.y_rows_without_candidates(), 0);
}

// Base and target: 5 samples on a line (d = |a - b|). C:
//   row 0 {0: .7, 1: .3}  row 1 {1: .04, 3: .02, 4: .01} (faint)  row 2 {} (empty)
//   row 3 {3: 1}          row 4 {3: .96, 4: .04}
// so column 2 is empty and column 4 holds only faint entries.
Instance FallbackInstance() {
  Instance in;
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k < 5; ++k) line.emplace_back(k, 0.0);
  in.shapes = {ShapeFromPoints(line), ShapeFromPoints(line)};
  in.base = 0;
  in.sigma = 0.25;
  in.graph = ModelGraph(2);
  EXPECT_TRUE(in.graph.AddMap({0, 1, 1.0, {0, kUnmapped, kUnmapped, 3, 4}}, {5, 5}).ok());
  EXPECT_TRUE(in.graph.AddMap({1, 0, 1.0, {0, 1, kUnmapped, kUnmapped, 4}}, {5, 5}).ok());
  in.soft = {SoftMap(), SoftFromTriplets(5, 5,
                                         {{0, 0, .7},
                                          {0, 1, .3},
                                          {1, 1, .04},
                                          {1, 3, .02},
                                          {1, 4, .01},
                                          {3, 3, 1.},
                                          {4, 3, .96},
                                          {4, 4, .04}})};
  return in;
}

TEST(JointCandidatesTest, FallbacksFollowTheRules) {
  const Instance in = FallbackInstance();
  sync_internal::JointCandidateCounts counts;
  const auto x = sync_internal::SelectJointCandidates(in.soft[1], in.shapes[0].distances,
                                                      0.05, 3, 32, &counts);
  const auto labels = [](const sync_internal::JointCandidates& c, int r) {
    return std::vector<int>(c.labels.begin() + c.offsets[r],
                            c.labels.begin() + c.offsets[r + 1]);
  };
  EXPECT_EQ(labels(x, 0), (std::vector<int>{0, 1}));
  EXPECT_EQ(labels(x, 1), (std::vector<int>{1, 3, 4}));  // the 3 largest faint entries
  EXPECT_EQ(labels(x, 2), (std::vector<int>{1, 3, 4}));  // nearest rows 1, 3: tie -> 1
  EXPECT_EQ(labels(x, 3), (std::vector<int>{3}));
  EXPECT_EQ(labels(x, 4), (std::vector<int>{3}));
  EXPECT_NEAR(x.values[x.offsets[1]], 0.04 / 0.07, 1e-12);  // renormalised
  EXPECT_EQ(counts.soft_fallback, 1);
  EXPECT_EQ(counts.neighbor_fallback, 1);

  sync_internal::JointCandidateCounts y_counts;
  const SoftMap transposed = in.soft[1].transpose();
  const auto y = sync_internal::SelectJointCandidates(transposed, in.shapes[1].distances,
                                                      0.05, 3, 32, &y_counts);
  EXPECT_EQ(labels(y, 0), (std::vector<int>{0}));
  EXPECT_EQ(labels(y, 1), (std::vector<int>{0}));
  EXPECT_EQ(labels(y, 2), (std::vector<int>{0}));  // empty column: column 1 (tie 1, 3)
  EXPECT_EQ(labels(y, 3), (std::vector<int>{3, 4}));
  EXPECT_EQ(labels(y, 4), (std::vector<int>{4, 1}));  // faint: .04, .01
  EXPECT_EQ(y_counts.soft_fallback, 1);
  EXPECT_EQ(y_counts.neighbor_fallback, 1);

  sync_internal::JointCandidateCounts capped;
  const auto c = sync_internal::SelectJointCandidates(in.soft[1], in.shapes[0].distances,
                                                      0.0, 1, 1, &capped);
  EXPECT_EQ(labels(c, 0), (std::vector<int>{0}));
  EXPECT_EQ(capped.capped, 3);  // rows 0, 1, 4 have more than one positive entry
}

TEST(JointOptimizationTest, PointsWithoutCandidatesStaySolvableAndAreCounted) {
  const Instance in = FallbackInstance();
  JointOptimizationSummary summary;
  const auto maps = OptimizeJointMaps(in.graph, in.shapes, in.base, in.soft, in.sigma,
                                      JointOptimizationOptions(), &summary);
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ(summary.x_rows_soft_fallback, 1);
  EXPECT_EQ(summary.x_rows_neighbor_fallback, 1);
  EXPECT_EQ(summary.y_rows_soft_fallback, 1);
  EXPECT_EQ(summary.y_rows_neighbor_fallback, 1);
  EXPECT_EQ(summary.x_rows_without_candidates(), 2);
  EXPECT_EQ(summary.y_rows_without_candidates(), 2);
  const PointMap& x = maps->x[1];
  const PointMap& y = maps->y[1];
  ASSERT_EQ(x.size(), 5u);
  ASSERT_EQ(y.size(), 5u);
  EXPECT_TRUE(x[1] == 1 || x[1] == 3 || x[1] == 4);
  EXPECT_TRUE(x[2] == 1 || x[2] == 3 || x[2] == 4);
  EXPECT_EQ(x[3], 3);
  EXPECT_EQ(y[2], 0);
  EXPECT_TRUE(y[4] == 4 || y[4] == 1);
  EXPECT_TRUE(maps->x[0].empty());
  EXPECT_TRUE(maps->y[0].empty());
  EXPECT_FALSE(summary.BriefReport().empty());
}

TEST(JointOptimizationTest, ThreadCountDoesNotChangeTheResult) {
  // 12 shapes of about 350 samples with dense random soft maps: n M_b >= 4096 (the
  // candidate selection's parallel loop) and far more than kJointParallelSlots slots
  // (the solver's and the problem's parallel loops).
  std::mt19937 rng(31);
  const Instance in = RandomInstance(rng, 12, 345, 360, 0.4);
  ASSERT_GE(12 * in.shapes[in.base].num_samples(), 4096);
  const int threads = omp_get_max_threads();
  std::vector<absl::StatusOr<BaseMaps>> maps;
  std::vector<JointOptimizationSummary> summaries(2);
  for (const int t : {1, 2}) {
    omp_set_num_threads(t);
    maps.push_back(OptimizeJointMaps(in.graph, in.shapes, in.base, in.soft, in.sigma,
                                     JointOptimizationOptions(), &summaries[t - 1]));
    ASSERT_TRUE(maps.back().ok()) << maps.back().status();
  }
  omp_set_num_threads(threads);
  EXPECT_GE(summaries[0].num_candidates, sync_internal::kJointParallelSlots);
  EXPECT_EQ(summaries[0].num_candidates, summaries[1].num_candidates);
  EXPECT_EQ(summaries[0].rows_capped, summaries[1].rows_capped);
  for (size_t i = 0; i < in.shapes.size(); ++i) {
    EXPECT_EQ(maps[0]->x[i], maps[1]->x[i]) << i;
    EXPECT_EQ(maps[0]->y[i], maps[1]->y[i]) << i;
  }
}

TEST(JointOptimizationTest, RejectsBadInputs) {
  const Instance in = FallbackInstance();
  const JointOptimizationOptions o;
  const auto run = [&](const Instance& v, int base, double sigma) {
    return OptimizeJointMaps(v.graph, v.shapes, base, v.soft, sigma, o).status().code();
  };
  EXPECT_EQ(run(in, 0, in.sigma), absl::StatusCode::kOk);
  EXPECT_EQ(run(in, 2, in.sigma), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run(in, -1, in.sigma), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run(in, 0, 0.0), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run(in, 0, std::nan("")), absl::StatusCode::kInvalidArgument);
  Instance v = in;
  v.soft[1] = SoftMap(5, 5);  // nothing reaches shape 1
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kFailedPrecondition);
  v.soft[1] = SoftMap(5, 4);
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  v.soft[1] = SoftFromTriplets(5, 5, {{0, 0, -1.0}});
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  v.soft[1] = SoftFromTriplets(5, 5, {{0, 0, std::nan("")}});
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  v = in;
  v.soft.pop_back();
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  v = in;
  v.shapes[1].distances.resize(4, 4);
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  v = in;
  v.graph = ModelGraph(3);
  EXPECT_EQ(run(v, 0, in.sigma), absl::StatusCode::kInvalidArgument);
  JointOptimizationOptions bad;
  bad.delta = 2.0;
  EXPECT_FALSE(OptimizeJointMaps(in.graph, in.shapes, 0, in.soft, in.sigma, bad).ok());

  BaseMaps maps{0, {{}, {0, 1, 2, 3, 4}}, {{}, {0, 1, 2, 3, 4}}};
  EXPECT_TRUE(EvaluateJointObjective(in.graph, in.shapes, maps, in.sigma, o).ok());
  maps.x[1][2] = 5;
  EXPECT_FALSE(EvaluateJointObjective(in.graph, in.shapes, maps, in.sigma, o).ok());
  maps.x[1] = {0, 1};
  EXPECT_FALSE(EvaluateJointObjective(in.graph, in.shapes, maps, in.sigma, o).ok());
  maps.x.pop_back();
  EXPECT_FALSE(EvaluateJointObjective(in.graph, in.shapes, maps, in.sigma, o).ok());
}

}  // namespace
}  // namespace cmaps
