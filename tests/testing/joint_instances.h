// Test helpers for the joint optimisation (Sec. 4): hand-built shapes and random
// instances, and eqs 10-12 evaluated plainly over dense matrices, independent of the
// solver's sparse evaluation.
#ifndef CMAPS_TESTS_TESTING_JOINT_INSTANCES_H_
#define CMAPS_TESTS_TESTING_JOINT_INSTANCES_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/joint_optimization.h"

namespace cmaps::test {

using Dense = std::vector<Eigen::MatrixXd>;

struct Instance {
  std::vector<Shape> shapes;
  ModelGraph graph;
  std::vector<SoftMap> soft;  // C_bi
  int base = 0;
  double sigma = 0.0;
};

inline Shape ShapeFromPoints(const std::vector<Eigen::Vector2d>& points) {
  Shape shape;
  const int m = static_cast<int>(points.size());
  shape.samples.resize(m);
  std::iota(shape.samples.begin(), shape.samples.end(), 0);
  shape.distances.resize(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      shape.distances(a, b) = static_cast<float>((points[a] - points[b]).norm());
    }
  }
  shape.max_distance = shape.distances.maxCoeff();
  return shape;
}

// `count` copies of a shape of four samples on a line, unit spacing.
inline std::vector<Shape> LineShapes(int count) {
  std::vector<Eigen::Vector2d> points;
  for (int s = 0; s < 4; ++s) points.emplace_back(s, 0.0);
  return std::vector<Shape>(count, ShapeFromPoints(points));
}

inline std::vector<int> SampleCounts(const std::vector<Shape>& shapes) {
  std::vector<int> counts;
  for (const Shape& s : shapes) counts.push_back(s.num_samples());
  return counts;
}

inline SoftMap SoftFromTriplets(int rows, int cols,
                                const std::vector<Eigen::Triplet<double>>& triplets) {
  SoftMap c(rows, cols);
  c.setFromTriplets(triplets.begin(), triplets.end());
  return c;
}

// Random points, random partial initial maps on random pairs, random sparse soft maps
// with empty rows, empty columns and rows without any entry above delta.
inline Instance RandomInstance(std::mt19937& rng, int n, int min_m, int max_m,
                               double edge_p) {
  Instance in;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const int m = std::uniform_int_distribution<int>(min_m, max_m)(rng);
    std::vector<Eigen::Vector2d> points(m);
    for (auto& p : points) p = {unit(rng), unit(rng)};
    in.shapes.push_back(ShapeFromPoints(points));
  }
  in.base = std::uniform_int_distribution<int>(0, n - 1)(rng);
  in.graph = ModelGraph(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j || unit(rng) > edge_p) continue;
      InitialMap m{i, j, 0.2 + unit(rng), {}};
      const int mj = in.shapes[j].num_samples();
      for (int s = 0; s < in.shapes[i].num_samples(); ++s) {
        m.map.push_back(unit(rng) < 0.15
                            ? kUnmapped
                            : std::uniform_int_distribution<int>(0, mj - 1)(rng));
      }
      EXPECT_TRUE(in.graph.AddMap(std::move(m), SampleCounts(in.shapes)).ok());
    }
  }
  const int mb = in.shapes[in.base].num_samples();
  in.soft.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    const int mi = in.shapes[i].num_samples();
    std::vector<Eigen::Triplet<double>> triplets;
    for (int s = 0; s < mb; ++s) {
      const double kind = unit(rng);
      if (kind < 0.1) continue;  // empty row
      const bool faint = kind < 0.2;
      for (int t = 0; t < mi; ++t) {
        if (unit(rng) < 0.35)
          triplets.emplace_back(s, t, (faint ? 0.04 : 1.0) * unit(rng));
      }
    }
    in.soft[i] = SoftFromTriplets(mb, mi, triplets);
  }
  in.sigma = 0.05 + 0.1 * unit(rng);
  return in;
}

// kNN of the base written out: the k nearest other samples, ties by smaller id.
inline std::vector<std::vector<int>> PlainKnn(const Shape& shape, int k) {
  const int m = shape.num_samples();
  k = std::min(k, m - 1);
  std::vector<std::vector<int>> result(m);
  for (int s = 0; s < m; ++s) {
    std::vector<int> others;
    for (int q = 0; q < m; ++q) {
      if (q != s) others.push_back(q);
    }
    std::sort(others.begin(), others.end(), [&](int a, int b) {
      const float da = shape.distances(s, a), db = shape.distances(s, b);
      return da != db ? da < db : a < b;
    });
    result[s].assign(others.begin(), others.begin() + k);
  }
  return result;
}

// alpha((s,t), X) = max over t' with d_T(t, t') <= r of w X(s, t')   (eq 10).
inline double Alpha(const InitialMap& m, const Shape& target, int s, int t, double r) {
  double best = 0.0;
  for (int t2 = 0; t2 < target.num_samples(); ++t2) {
    const double x = m.map[s] == t2 ? 1.0 : 0.0;
    if (target.distances(t, t2) <= r) best = std::max(best, m.weight * x);
  }
  return best;
}

// Eqs 10-12 over dense X[i] (M_b x M_i) and Y[i] (M_i x M_b), summed as written.
inline JointObjectiveTerms BruteForce(const Instance& in, const Dense& x, const Dense& y,
                                      const JointOptimizationOptions& o) {
  const double r = o.alignment_radius_sigmas * in.sigma;
  const int b = in.base;
  const Shape& sb = in.shapes[b];
  const int mb = sb.num_samples();
  JointObjectiveTerms f;
  for (const InitialMap& m : in.graph.maps()) {
    const int i = m.source, j = m.target;
    if (i == b) {
      for (int s = 0; s < mb; ++s) {
        for (int t = 0; t < in.shapes[j].num_samples(); ++t) {
          f.align_forward += x[j](s, t) * Alpha(m, in.shapes[j], s, t, r) / mb;
        }
      }
    } else if (j == b) {
      const int mi = in.shapes[i].num_samples();
      for (int s = 0; s < mb; ++s) {
        for (int t = 0; t < mi; ++t) {
          f.align_backward += y[i](t, s) * Alpha(m, sb, t, s, r) / mi;
        }
      }
    } else {
      for (int s = 0; s < mb; ++s) {
        for (int t = 0; t < in.shapes[i].num_samples(); ++t) {
          for (int t2 = 0; t2 < in.shapes[j].num_samples(); ++t2) {
            f.align_pairs +=
                x[i](s, t) * y[j](t2, s) * Alpha(m, in.shapes[j], t, t2, r) / mb;
          }
        }
      }
    }
  }
  const auto knn = PlainKnn(sb, o.neighbors);
  const int edges = mb * static_cast<int>(knn[0].size());
  for (int i = 0; i < static_cast<int>(in.shapes.size()); ++i) {
    if (i == b) continue;
    const Shape& si = in.shapes[i];
    const int mi = si.num_samples();
    for (int s = 0; s < mb; ++s) {
      for (const int s2 : knn[s]) {
        for (int t = 0; t < mi; ++t) {
          for (int t2 = 0; t2 < mi; ++t2) {
            const double w = std::abs(static_cast<double>(sb.distances(s, s2)) -
                                      static_cast<double>(si.distances(t, t2))) <= r;
            f.neighbors += x[i](s, t) * w * x[i](s2, t2) / edges;
          }
        }
      }
    }
    // align_2(Y_ib, X_bi) with X^init = identity on S_b (eq 12).
    for (int t = 0; t < mi; ++t) {
      for (int s = 0; s < mb; ++s) {
        for (int s2 = 0; s2 < mb; ++s2) {
          const double id = sb.distances(s2, s) <= r ? 1.0 : 0.0;
          f.regularization += y[i](t, s) * x[i](s2, t) * id;
        }
      }
    }
  }
  if (o.normalize_regularization) f.regularization /= mb;
  f.total = f.align() + o.lambda * f.neighbors + o.mu * f.regularization;
  return f;
}

inline void DenseFromMaps(const Instance& in, const BaseMaps& maps, Dense* x, Dense* y) {
  const int n = static_cast<int>(in.shapes.size());
  const int mb = in.shapes[in.base].num_samples();
  x->assign(n, Eigen::MatrixXd());
  y->assign(n, Eigen::MatrixXd());
  for (int i = 0; i < n; ++i) {
    if (i == in.base) continue;
    const int mi = in.shapes[i].num_samples();
    (*x)[i] = Eigen::MatrixXd::Zero(mb, mi);
    (*y)[i] = Eigen::MatrixXd::Zero(mi, mb);
    for (int s = 0; s < mb; ++s) {
      if (maps.x[i][s] != kUnmapped) (*x)[i](s, maps.x[i][s]) = 1.0;
    }
    for (int t = 0; t < mi; ++t) {
      if (maps.y[i][t] != kUnmapped) (*y)[i](t, maps.y[i][t]) = 1.0;
    }
  }
}

inline void ExpectTermsNear(const JointObjectiveTerms& a, const JointObjectiveTerms& b) {
  const auto tol = [](double v) { return 1e-9 * std::max(1.0, std::abs(v)); };
  EXPECT_NEAR(a.align_forward, b.align_forward, tol(b.align_forward));
  EXPECT_NEAR(a.align_backward, b.align_backward, tol(b.align_backward));
  EXPECT_NEAR(a.align_pairs, b.align_pairs, tol(b.align_pairs));
  EXPECT_NEAR(a.neighbors, b.neighbors, tol(b.neighbors));
  EXPECT_NEAR(a.regularization, b.regularization, tol(b.regularization));
  EXPECT_NEAR(a.total, b.total, tol(b.total));
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_JOINT_INSTANCES_H_
