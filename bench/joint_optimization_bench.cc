// Benchmarks of the joint point-to-point map optimisation (Sec. 4, eq 13) on synthetic
// collections with known ground truth: n near-isometric copies of a rectangle (which,
// like a body, has a mirror symmetry), M jittered-grid samples each, a ring model graph
// of valence 6 with noisy initial maps (some points and some whole maps mirrored), and
// soft maps shaped like diffusion output (a blurred peak at the true image, sometimes a
// competing mirrored or drifted peak), 3-10 entries above delta per row.
//
//   BM_JointOptimization/20/512: one optimisation, 20 shapes x 512 samples.
//   BM_RegularizationScaling/M/normalised/seed: error of X and Y against ground truth
//     with F_reg / M (normalised = 1) and the paper's literal eq 12 (normalised = 0),
//     8 shapes.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "cmaps/sync/joint_optimization.h"

namespace cmaps {
namespace {

struct Collection {
  std::vector<Shape> shapes;
  std::vector<std::vector<Eigen::Vector2d>> params;  // positions on the rectangle
  ModelGraph graph;
  std::vector<SoftMap> soft;
  int base = 0;
  double sigma = 0.0;
};

int Nearest(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p) {
  int best = 0;
  for (int k = 1; k < static_cast<int>(points.size()); ++k) {
    if ((points[k] - p).squaredNorm() < (points[best] - p).squaredNorm()) best = k;
  }
  return best;
}

PointMap TrueMap(const Collection& c, int i, int j) {
  PointMap map(c.params[i].size());
  for (size_t k = 0; k < map.size(); ++k) map[k] = Nearest(c.params[j], c.params[i][k]);
  return map;
}

Eigen::Vector2d Mirror(const Eigen::Vector2d& p) { return {2.0 - p.x(), p.y()}; }

Collection MakeCollection(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Collection c;
  const int columns = std::max(1, static_cast<int>(std::lround(std::sqrt(2.0 * m))));
  double max_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    std::vector<Eigen::Vector2d> params;
    for (int k = 0; k < m; ++k) {
      const int a = k % columns, b = k / columns;
      const int rows = (m + columns - 1) / columns;
      params.emplace_back(2.0 * (a + unit(rng)) / columns, (b + unit(rng)) / rows);
    }
    // Near-isometric deformation: a per-shape stretch and a mild bend.
    const double sx = 0.9 + 0.2 * unit(rng), sy = 0.9 + 0.2 * unit(rng);
    const double bend = 0.1 * unit(rng);
    Shape shape;
    shape.samples.resize(m);
    shape.distances.resize(m, m);
    std::vector<Eigen::Vector2d> embedded(m);
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector2d& p = params[k];
      embedded[k] = {sx * p.x(), sy * p.y() + bend * (p.x() - 1.0) * (p.x() - 1.0)};
    }
    const double scale = std::sqrt(2.0 * sx * sy);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        shape.distances(a, b) =
            static_cast<float>((embedded[a] - embedded[b]).norm() / scale);
      }
    }
    shape.max_distance = shape.distances.maxCoeff();
    max_sum += shape.max_distance;
    c.shapes.push_back(std::move(shape));
    c.params.push_back(std::move(params));
  }
  c.sigma = 0.05 * max_sum / n;

  // Ring model graph, valence 6, noisy initial maps; one map in five mirrored.
  std::vector<int> counts(n, m);
  c.graph = ModelGraph(n);
  for (int i = 0; i < n; ++i) {
    for (const int offset : {1, 2, 3}) {
      for (const int j : {(i + offset) % n, (i + n - offset) % n}) {
        if (j == i || c.graph.Find(i, j) != nullptr) continue;
        const bool flipped = unit(rng) < 0.2;
        InitialMap map{i, j, 0.5 + 0.5 * unit(rng), PointMap(m)};
        for (int k = 0; k < m; ++k) {
          const double kind = unit(rng);
          Eigen::Vector2d p = c.params[i][k];
          if (flipped != (kind < 0.1)) p = Mirror(p);
          map.map[k] = kind > 0.9 ? static_cast<int>(rng() % m) : Nearest(c.params[j], p);
        }
        if (!c.graph.AddMap(std::move(map), counts).ok()) std::abort();
      }
    }
  }

  // Soft maps from the base: a blurred true peak, sometimes a competing peak.
  c.soft.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == c.base) continue;
    std::vector<Eigen::Triplet<double>> triplets;
    std::vector<int> order(m);
    for (int s = 0; s < m; ++s) {
      std::vector<std::pair<Eigen::Vector2d, double>> peaks = {
          {c.params[c.base][s], 1.0}};
      const double kind = unit(rng);
      if (kind < 0.25) {
        peaks.emplace_back(Mirror(c.params[c.base][s]), 0.6 + 0.6 * unit(rng));
      } else if (kind < 0.32) {
        peaks[0].first += Eigen::Vector2d(0.3 * unit(rng) - 0.15, 0.3 * unit(rng) - 0.15);
      }
      std::vector<double> row(m, 0.0);
      for (const auto& [p, mass] : peaks) {
        const int centre = Nearest(c.params[i], p);
        for (int k = 0; k < m; ++k) order[k] = k;
        const int blur = 3 + static_cast<int>(rng() % 4);
        std::partial_sort(
            order.begin(), order.begin() + blur + 1, order.end(), [&](int a, int b) {
              return c.shapes[i].distances(centre, a) < c.shapes[i].distances(centre, b);
            });
        for (int k = 0; k <= blur; ++k) {
          const double d = c.shapes[i].distances(centre, order[k]) / c.sigma;
          row[order[k]] += mass * std::exp(-0.5 * d * d);
        }
      }
      double sum = 0.0;
      for (const double v : row) sum += v;
      for (int t = 0; t < m; ++t) {
        if (row[t] > 1e-3 * sum) triplets.emplace_back(s, t, row[t] / sum);
      }
    }
    c.soft[i].resize(m, m);
    c.soft[i].setFromTriplets(triplets.begin(), triplets.end());
  }
  return c;
}

// Mean distance to the true image (in sigmas), and the fraction within 2 sigma.
struct MapError {
  double mean_sigmas = 0.0;
  double within = 0.0;
};

MapError Error(const Collection& c, int from, int to, const PointMap& map) {
  const PointMap truth = TrueMap(c, from, to);
  MapError e;
  for (size_t k = 0; k < map.size(); ++k) {
    const double d = c.shapes[to].distances(map[k], truth[k]) / c.sigma;
    e.mean_sigmas += d / map.size();
    e.within += (d <= 2.0 ? 1.0 : 0.0) / map.size();
  }
  return e;
}

void ReportErrors(benchmark::State& state, const Collection& c, const BaseMaps& maps) {
  const int n = static_cast<int>(c.shapes.size());
  MapError x, y, soft;
  for (int i = 0; i < n; ++i) {
    if (i == c.base) continue;
    PointMap argmax(c.soft[i].rows());
    for (int s = 0; s < c.soft[i].rows(); ++s) {
      double best = -1.0;
      for (SoftMap::InnerIterator it(c.soft[i], s); it; ++it) {
        if (it.value() > best) {
          best = it.value();
          argmax[s] = static_cast<int>(it.col());
        }
      }
    }
    const MapError ex = Error(c, c.base, i, maps.x[i]);
    const MapError ey = Error(c, i, c.base, maps.y[i]);
    const MapError es = Error(c, c.base, i, argmax);
    x.mean_sigmas += ex.mean_sigmas / (n - 1);
    x.within += ex.within / (n - 1);
    y.mean_sigmas += ey.mean_sigmas / (n - 1);
    y.within += ey.within / (n - 1);
    soft.mean_sigmas += es.mean_sigmas / (n - 1);
    soft.within += es.within / (n - 1);
  }
  state.counters["x_err_sigmas"] = x.mean_sigmas;
  state.counters["x_within_2sigma"] = x.within;
  state.counters["y_err_sigmas"] = y.mean_sigmas;
  state.counters["y_within_2sigma"] = y.within;
  state.counters["argmaxC_err_sigmas"] = soft.mean_sigmas;
  state.counters["argmaxC_within_2sigma"] = soft.within;
}

void BM_JointOptimization(benchmark::State& state) {
  const Collection c = MakeCollection(static_cast<int>(state.range(0)),
                                      static_cast<int>(state.range(1)), 1);
  JointOptimizationOptions options;
  if (state.range(2) >= 0) options.max_iterations = static_cast<int>(state.range(2));
  JointOptimizationSummary summary;
  BaseMaps maps;
  for (auto _ : state) {
    auto result =
        OptimizeJointMaps(c.graph, c.shapes, c.base, c.soft, c.sigma, options, &summary);
    if (!result.ok()) {
      state.SkipWithError(result.status().ToString().c_str());
      return;
    }
    maps = *std::move(result);
  }
  state.counters["candidates_per_row"] =
      static_cast<double>(summary.num_candidates) / summary.num_rows;
  state.counters["iterations"] = summary.iterations;
  state.counters["icm_changes"] = summary.icm_changes;
  state.counters["F_relaxed0"] = summary.relaxed_initial;
  state.counters["F_relaxed"] = summary.relaxed_final;
  state.counters["F_rounded"] = summary.rounded.total;
  state.counters["F_final"] = summary.final_terms.total;
  state.counters["setup_s"] = summary.setup_seconds;
  state.counters["climb_s"] = summary.climbing_seconds;
  state.counters["icm_s"] = summary.icm_seconds;
  ReportErrors(state, c, maps);
  state.SetLabel(summary.BriefReport());
  if (std::getenv("JOINT_TRACE") != nullptr) {
    for (size_t k = 0; k < summary.objective_trace.size(); ++k) {
      std::fprintf(stderr, "trace %zu %.6f\n", k, summary.objective_trace[k]);
    }
  }
}
BENCHMARK(BM_JointOptimization)
    ->ArgNames({"n", "M", "iterations"})
    ->Args({20, 512, -1})  // the defaults
    ->Args({20, 512, 0})   // rounding C itself, then ICM
    ->Args({20, 512, 5})
    ->Args({20, 512, 10})
    ->Args({20, 512, 20})
    ->Args({20, 512, 100})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_RegularizationScaling(benchmark::State& state) {
  const Collection c = MakeCollection(8, static_cast<int>(state.range(0)),
                                      static_cast<unsigned>(state.range(2)));
  JointOptimizationOptions options;
  options.normalize_regularization = state.range(1) != 0;
  JointOptimizationSummary summary;
  BaseMaps maps;
  for (auto _ : state) {
    maps =
        *OptimizeJointMaps(c.graph, c.shapes, c.base, c.soft, c.sigma, options, &summary);
  }
  ReportErrors(state, c, maps);
  const JointObjectiveTerms& f = summary.final_terms;
  const double reg = options.mu * f.regularization;
  state.counters["share_align"] = f.align() / f.total;
  state.counters["share_nb"] = options.lambda * f.neighbors / f.total;
  state.counters["share_reg"] = reg / f.total;
}
BENCHMARK(BM_RegularizationScaling)
    ->ArgsProduct({{128, 512}, {1, 0}, {1, 2, 3}})
    ->ArgNames({"M", "normalised", "seed"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace cmaps

BENCHMARK_MAIN();
