// Benchmark of one sharpening (Sec. 3.2) of realistic 512-sample soft maps, with sigma
// = 0.05 x the mean max distance (CollectionSigma). The paper reports 0.01 s to 0.2 s
// per sharpening.
//  - Spheres: two smoothly deformed spheres (Euclidean distances normalised by
//    sqrt(area) like Shape::distances); the ground truth is the identity.
//  - Faust: FAUST tr_reg_000 -> tr_reg_001 from ../shared/data/faust10 (geodesic
//    farthest-point samples, PreprocessShape); the ground truth is vertex k <-> vertex
//    k, snapped to samples. Skipped when the data is absent.
// Maps: a noisy blurred map with ~nnz non-zeros per row plus outliers (what diffusion
// produces), and a point map with wrong rows (what the first diffusion step sharpens).
// Counters: climbing iterations, non-zeros per row in and out, F in and out, the share
// of rows whose peak is the true image and the mean geodesic error of the peaks
// (normalised units) in and out.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <vector>

#include "cmaps/mesh/mesh_io.h"
#include "cmaps/shape/shape.h"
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

// A pair of shapes, sigma, and the true image of every source sample.
struct Pair {
  Shape source;
  Shape target;
  double sigma = 0.0;
  std::vector<int> truth;
};

const Pair* SpherePair() {
  static const Pair* pair = [] {
    auto* p = new Pair;
    p->source = DeformedSphere(0.10, 0.0);
    p->target = DeformedSphere(0.20, 0.7);
    const Shape shapes[] = {p->source, p->target};
    p->sigma = CollectionSigma(shapes);
    p->truth.resize(kSamples);
    std::iota(p->truth.begin(), p->truth.end(), 0);
    return p;
  }();
  return pair;
}

const Pair* FaustPair() {
  static const Pair* pair = []() -> Pair* {
    const std::filesystem::path dir =
        std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust10";
    PreprocessOptions options;
    options.num_samples = kSamples;
    options.metric = Metric::kGeodesic;
    std::vector<Shape> shapes;
    for (const char* name : {"tr_reg_000.ply", "tr_reg_001.ply"}) {
      absl::StatusOr<TriangleMesh> mesh = LoadMesh(dir / name);
      if (!mesh.ok()) return nullptr;
      absl::StatusOr<Shape> shape = PreprocessShape(*std::move(mesh), options);
      if (!shape.ok()) return nullptr;
      shapes.push_back(*std::move(shape));
    }
    auto* p = new Pair;
    p->sigma = CollectionSigma(shapes);
    p->source = std::move(shapes[0]);
    p->target = std::move(shapes[1]);
    // Same connectivity: sample s (vertex v of the source) truly maps to vertex v of
    // the target, i.e. to the target sample whose Voronoi cell holds v.
    for (int v : p->source.samples) p->truth.push_back(p->target.vertex_to_sample[v]);
    return p;
  }();
  return pair;
}

// Row s: the `nnz` target samples nearest to a centre (the true image, or for a third
// of the rows its nearest neighbour) weighted by a Gaussian of their distance with
// multiplicative noise, plus two random outliers with small mass (a symmetric flip or
// a bad initial map), rows summing to 1.
SoftMap NoisyBlurredMap(const Pair& pair, int nnz, std::mt19937& rng) {
  const Shape& target = pair.target;
  const int m = target.num_samples();
  std::uniform_real_distribution<double> noise(0.5, 1.5);
  std::uniform_int_distribution<int> any(0, m - 1);
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<int> order(m);
  for (int s = 0; s < pair.source.num_samples(); ++s) {
    const int truth = pair.truth[s];
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + 2, order.end(), [&](int a, int b) {
      return target.distances(truth, a) < target.distances(truth, b);
    });
    const int centre =
        std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? order[1] : truth;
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
  SoftMap map(pair.source.num_samples(), m);
  map.setFromTriplets(triplets.begin(), triplets.end());  // duplicates are summed
  map.makeCompressed();
  return map;
}

// The true point map with a share of rows sent to random samples.
SoftMap NoisyPointMap(const Pair& pair, double error_rate, std::mt19937& rng) {
  const int m = pair.target.num_samples();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> any(0, m - 1);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int s = 0; s < pair.source.num_samples(); ++s) {
    triplets.emplace_back(s, u(rng) < error_rate ? any(rng) : pair.truth[s], 1.0);
  }
  SoftMap map(pair.source.num_samples(), m);
  map.setFromTriplets(triplets.begin(), triplets.end());
  return map;
}

struct PeakQuality {
  double correct = 0.0;     // share of rows whose largest entry is the true image
  double mean_error = 0.0;  // mean d_T(peak, true image) over rows with mass
};

PeakQuality Peaks(const SoftMap& map, const Pair& pair) {
  PeakQuality q;
  int rows = 0;
  for (int s = 0; s < map.rows(); ++s) {
    double best = -1.0;
    int arg = -1;
    for (SoftMap::InnerIterator it(map, s); it; ++it) {
      if (it.value() > best) best = it.value(), arg = static_cast<int>(it.col());
    }
    if (arg < 0) continue;
    ++rows;
    q.correct += arg == pair.truth[s] ? 1.0 : 0.0;
    q.mean_error += pair.target.distances(arg, pair.truth[s]);
  }
  if (rows > 0) q.correct /= rows, q.mean_error /= rows;
  return q;
}

void RunSharpening(benchmark::State& state, const Pair& pair, const SoftMap& map,
                   SharpeningOptions options) {
  absl::StatusOr<SharpeningContext> context =
      MakeSharpeningContext(pair.source, pair.target, pair.sigma, options);
  if (!context.ok()) {
    state.SkipWithError(context.status().ToString().c_str());
    return;
  }
  SharpeningSummary summary;
  SoftMap sharp;
  for (auto _ : state) {
    absl::StatusOr<SoftMap> result = Sharpen(map, *context, options, &summary);
    if (!result.ok()) {
      state.SkipWithError(result.status().ToString().c_str());
      return;
    }
    sharp = *std::move(result);
    benchmark::DoNotOptimize(sharp);
  }
  const PeakQuality in = Peaks(map, pair);
  const PeakQuality out = Peaks(sharp, pair);
  state.counters["iters"] = summary.iterations;
  state.counters["nnz_in"] = summary.mean_row_nonzeros_before;
  state.counters["nnz_out"] = summary.mean_row_nonzeros_after;
  state.counters["F_in"] = summary.input_objective;
  state.counters["F_out"] =
      summary.returned_input ? summary.input_objective : summary.pruned_objective;
  state.counters["peak_in"] = in.correct;
  state.counters["peak_out"] = out.correct;
  state.counters["err_in"] = in.mean_error;
  state.counters["err_out"] = out.mean_error;
  state.counters["rejected"] = summary.rejected_prunings;
  state.counters["rejected_p"] = summary.rejected_accelerations;
}

const Pair* PairFor(int which) { return which == 0 ? SpherePair() : FaustPair(); }

// The climb of argument `climb`: 0 the plain Baum-Eagon climb (exponent 1, 30
// iterations), 1 the accelerated one (exponent 4, 8 iterations).
void SetClimb(int climb, SharpeningOptions& options) {
  options.climb_exponent = climb == 0 ? 1.0 : 4.0;
  options.max_iterations = climb == 0 ? 30 : 8;
}

// Arguments: {pair (0 spheres, 1 FAUST), non-zeros per row, active set (0 off,
// 1 default), threads, climb}.
void BM_SharpenBlurred(benchmark::State& state) {
  const Pair* pair = PairFor(static_cast<int>(state.range(0)));
  if (pair == nullptr) {
    state.SkipWithError("../shared/data/faust10 is not available");
    return;
  }
  std::mt19937 rng(42);
  const SoftMap map = NoisyBlurredMap(*pair, static_cast<int>(state.range(1)), rng);
  SharpeningOptions options;
  if (state.range(2) == 0) options.active_threshold = 0.0;
  options.num_threads = static_cast<int>(state.range(3));
  SetClimb(static_cast<int>(state.range(4)), options);
  RunSharpening(state, *pair, map, options);
}

// Arguments: {pair (0 spheres, 1 FAUST), percentage of wrong rows, threads, climb}.
void BM_SharpenPointMap(benchmark::State& state) {
  const Pair* pair = PairFor(static_cast<int>(state.range(0)));
  if (pair == nullptr) {
    state.SkipWithError("../shared/data/faust10 is not available");
    return;
  }
  std::mt19937 rng(7);
  const SoftMap map = NoisyPointMap(*pair, state.range(1) / 100.0, rng);
  SharpeningOptions options;
  options.num_threads = static_cast<int>(state.range(2));
  SetClimb(static_cast<int>(state.range(3)), options);
  RunSharpening(state, *pair, map, options);
}

BENCHMARK(BM_SharpenBlurred)
    ->ArgNames({"faust", "nnz", "active", "threads", "climb"})
    ->ArgsProduct({{0}, {10, 20, 30}, {0, 1}, {1, 2}, {0, 1}})
    ->ArgsProduct({{1}, {10, 20}, {1}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SharpenPointMap)
    ->ArgNames({"faust", "wrong_percent", "threads", "climb"})
    ->ArgsProduct({{0, 1}, {0, 20}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace cmaps

BENCHMARK_MAIN();
