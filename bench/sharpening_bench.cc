// Benchmark of one sharpening (Sec. 3.2) of a realistic soft map: 512 samples on two
// smoothly deformed spheres (Euclidean distances, normalised by sqrt(area) like
// Shape::distances), sigma = 0.05 x mean max distance as CollectionSigma gives, and a
// noisy blurred map with ~nnz non-zeros per row plus a few outliers per row. The paper
// reports 0.01 s to 0.2 s per sharpening. Also a point map with wrong rows (what the
// first diffusion step sharpens). Counters: climbing iterations, non-zeros per row in
// and out, F in and out, the share of rows whose peak is the true image in and out.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "cmaps/sync/sharpening.h"

namespace cmaps {
namespace {

constexpr int kSamples = 512;

// Fibonacci points on the unit sphere pushed along the normal by a smooth bump field;
// point i of both shapes corresponds (the ground truth is the identity). The points are
// listed in a fixed random order: farthest-point samples of real shapes have no spatial
// coherence in their ids either (and memory locality depends on it).
Shape DeformedSphere(double amplitude, double phase) {
  std::vector<int> order(kSamples);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(2012));
  std::vector<Eigen::Vector3d> points(kSamples);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kSamples; ++k) {
    const int i = order[k];
    const double z = 1.0 - 2.0 * (i + 0.5) / kSamples;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d p(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const double bump = 1.0 + amplitude * std::sin(3.0 * p.x() + phase) *
                                  std::cos(2.0 * p.y() - phase) * (1.0 + 0.5 * p.z());
    points[k] = bump * p;
  }
  Shape shape;
  shape.name = "deformed_sphere";
  shape.metric = Metric::kEuclidean;
  shape.samples.resize(kSamples);
  std::iota(shape.samples.begin(), shape.samples.end(), 0);
  shape.area = 4.0 * M_PI;  // close enough for the normalisation
  shape.scale = std::sqrt(shape.area);
  shape.distances.resize(kSamples, kSamples);
  for (int i = 0; i < kSamples; ++i) {
    for (int j = 0; j < kSamples; ++j) {
      shape.distances(i, j) =
          static_cast<float>((points[i] - points[j]).norm() / shape.scale);
    }
  }
  shape.max_distance = shape.distances.maxCoeff();
  return shape;
}

// Row s: the `nnz` target samples nearest to a centre (s, or for a third of the rows its
// nearest neighbour) weighted by a Gaussian of their distance with multiplicative
// noise, plus two random outliers
// with small mass (a symmetric flip or a bad initial map), rows summing to 1.
SoftMap NoisyBlurredMap(const Shape& target, int nnz, std::mt19937& rng) {
  std::uniform_real_distribution<double> noise(0.5, 1.5);
  std::uniform_int_distribution<int> any(0, kSamples - 1);
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<int> order(kSamples);
  for (int s = 0; s < kSamples; ++s) {
    // A third of the rows are centred on a neighbour of the true image s.
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + 2, order.end(), [&](int a, int b) {
      return target.distances(s, a) < target.distances(s, b);
    });
    const int centre = std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? order[1] : s;
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + nnz, order.end(), [&](int a, int b) {
      return target.distances(centre, a) < target.distances(centre, b);
    });
    const double radius = target.distances(centre, order[nnz - 1]);
    double total = 0.0;
    std::vector<std::pair<int, double>> row;
    for (int i = 0; i < nnz; ++i) {
      const double d = target.distances(centre, order[i]) / radius;
      row.emplace_back(order[i], std::exp(-2.0 * d * d) * noise(rng));
    }
    for (int i = 0; i < 2; ++i) row.emplace_back(any(rng), 0.02 * noise(rng));
    for (const auto& [t, v] : row) total += v;
    for (const auto& [t, v] : row) triplets.emplace_back(s, t, v / total);
  }
  SoftMap map(kSamples, kSamples);
  map.setFromTriplets(triplets.begin(), triplets.end());  // duplicates are summed
  map.makeCompressed();
  return map;
}

// A point map (the first diffusion step sharpens X_init): the identity with a share of
// rows sent to random samples.
SoftMap NoisyPointMap(double error_rate, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> any(0, kSamples - 1);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int s = 0; s < kSamples; ++s) {
    triplets.emplace_back(s, u(rng) < error_rate ? any(rng) : s, 1.0);
  }
  SoftMap map(kSamples, kSamples);
  map.setFromTriplets(triplets.begin(), triplets.end());
  return map;
}

struct Fixture {
  Shape source = DeformedSphere(0.10, 0.0);
  Shape target = DeformedSphere(0.20, 0.7);
  double sigma = 0.05 * 0.5 * (source.max_distance + target.max_distance);
};

const Fixture& SharedFixture() {
  static const Fixture* fixture = new Fixture();
  return *fixture;
}

int CorrectPeaks(const SoftMap& map) {
  int correct = 0;
  for (int s = 0; s < kSamples; ++s) {
    double best = -1.0;
    int arg = -1;
    for (SoftMap::InnerIterator it(map, s); it; ++it) {
      if (it.value() > best) best = it.value(), arg = static_cast<int>(it.col());
    }
    correct += arg == s ? 1 : 0;
  }
  return correct;
}

void RunSharpening(benchmark::State& state, const SoftMap& map,
                   SharpeningOptions options) {
  const Fixture& f = SharedFixture();
  absl::StatusOr<SharpeningContext> context =
      MakeSharpeningContext(f.source, f.target, f.sigma, options);
  if (!context.ok()) {
    state.SkipWithError(context.status().ToString().c_str());
    return;
  }
  SharpeningSummary summary;
  int correct = 0;
  for (auto _ : state) {
    SoftMap sharp = Sharpen(map, *context, options, &summary);
    benchmark::DoNotOptimize(sharp);
    state.PauseTiming();
    correct = CorrectPeaks(sharp);
    state.ResumeTiming();
  }
  if (!summary.status.ok()) {
    state.SkipWithError(summary.status.ToString().c_str());
    return;
  }
  state.counters["iters"] = summary.iterations;
  state.counters["nnz_in"] = summary.mean_row_nonzeros_before;
  state.counters["nnz_out"] = summary.mean_row_nonzeros_after;
  state.counters["F_in"] = summary.input_objective;
  state.counters["F_out"] =
      summary.returned_input ? summary.input_objective : summary.pruned_objective;
  state.counters["peak_in"] = static_cast<double>(CorrectPeaks(map)) / kSamples;
  state.counters["peak_out"] = static_cast<double>(correct) / kSamples;
  state.counters["rejected"] = summary.rejected_prunings;
}

// Arguments: {non-zeros per row, active set (0: off, 1: default), threads}.
void BM_SharpenBlurred512(benchmark::State& state) {
  std::mt19937 rng(42);
  const SoftMap map =
      NoisyBlurredMap(SharedFixture().target, static_cast<int>(state.range(0)), rng);
  SharpeningOptions options;
  if (state.range(1) == 0) options.active_threshold = 0.0;
  options.num_threads = static_cast<int>(state.range(2));
  RunSharpening(state, map, options);
}

// Arguments: {percentage of wrong rows, threads}.
void BM_SharpenPointMap512(benchmark::State& state) {
  std::mt19937 rng(7);
  const SoftMap map = NoisyPointMap(state.range(0) / 100.0, rng);
  SharpeningOptions options;
  options.num_threads = static_cast<int>(state.range(1));
  RunSharpening(state, map, options);
}

BENCHMARK(BM_SharpenBlurred512)
    ->ArgNames({"nnz", "active", "threads"})
    ->ArgsProduct({{10, 20, 30}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SharpenPointMap512)
    ->ArgNames({"wrong_percent", "threads"})
    ->ArgsProduct({{0, 20}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace cmaps

BENCHMARK_MAIN();
