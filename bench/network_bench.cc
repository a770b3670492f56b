// Benchmarks of the correspondence network (Sec. 5) on synthetic collections: noisy,
// re-ordered copies of one random 3D point cloud with M = 512 samples and Euclidean
// distances, base maps from the ground truth with random errors and torn (scrambled)
// regions. Figures: one point lookup (goal < 1 us median), a whole phi_ij on 512
// samples (goal < 100 us), network + index build time and memory (goal < 50 MB for 100
// shapes x 512 samples with 3-5 bases).
//
//   build/bench/network_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "cmaps/network/network.h"
#include "cmaps/network/network_codec.h"
#include "cmaps/network/quality.h"
#include "cmaps/shape/shape.h"
#include "network_instance.h"

namespace cmaps {
namespace {

using bench::Instance;
using bench::kSamples;
using bench::MakeInstance;

// The greedy of Sec. 5.3 tries every pair of M_B (396 at n = 100, 5 bases); on a
// loaded 2-core machine that takes minutes, so by default n = 100 tries the first 40
// candidates (the figure per candidate extrapolates); CMAPS_BENCH_FULL=1 tries all.
// CMAPS_BENCH_RELAX=1 sets NetworkOptions::relax_cycle_bound.
int CandidateCap(int n) {
  const char* full = std::getenv("CMAPS_BENCH_FULL");
  return n <= 20 || (full != nullptr && full[0] == '1') ? -1 : 40;
}

Instance& Get(int n) {
  static std::map<int, std::unique_ptr<Instance>> cache;
  std::unique_ptr<Instance>& slot = cache[n];
  if (!slot) {
    slot = std::make_unique<Instance>(MakeInstance(n));
    NetworkOptions options;
    options.max_candidates = CandidateCap(n);
    const char* relax = std::getenv("CMAPS_BENCH_RELAX");
    options.relax_cycle_bound = relax != nullptr && relax[0] == '1';
    absl::StatusOr<Network> network =
        BuildNetwork(slot->shapes, slot->bases, slot->sigma, options, &slot->summary);
    if (!network.ok()) std::abort();
    slot->network = std::make_unique<Network>(*std::move(network));
  }
  return *slot;
}

void BM_PointLookup(benchmark::State& state) {
  const Instance& inst = Get(static_cast<int>(state.range(0)));
  const bool with_route = state.range(1) != 0;
  const int n = inst.network->num_shapes();
  std::mt19937_64 rng(1);
  std::vector<std::array<int, 3>> queries(4096);
  for (auto& q : queries) {
    q = {static_cast<int>(rng() % n), static_cast<int>(rng() % kSamples),
         static_cast<int>(rng() % n)};
  }
  size_t k = 0;
  for (auto _ : state) {
    const auto& q = queries[k++ & 4095];
    absl::StatusOr<PointLookup> r = inst.network->Lookup(q[0], q[1], q[2], with_route);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PointLookup)->ArgsProduct({{20, 100}, {0, 1}})->ArgNames({"n", "route"});

void BM_MapSamples(benchmark::State& state) {
  const Instance& inst = Get(static_cast<int>(state.range(0)));
  const int n = inst.network->num_shapes();
  std::mt19937_64 rng(2);
  for (auto _ : state) {
    int i = static_cast<int>(rng() % n), j = static_cast<int>(rng() % n);
    if (i == j) j = (j + 1) % n;
    absl::StatusOr<PointMap> phi = inst.network->MapSamples(i, j);
    benchmark::DoNotOptimize(phi);
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_MapSamples)->Arg(20)->Arg(100)->ArgName("n");

// The build of the cached instance, timed once by NetworkSummary (builds of 100 shapes
// take long enough that one run is the figure; repeat the binary for a spread).
void BM_BuildNetwork(benchmark::State& state) {
  const Instance& inst = Get(static_cast<int>(state.range(0)));
  const NetworkSummary& summary = inst.summary;
  for (auto _ : state) state.SetIterationTime(summary.total_seconds);
  state.counters["index_MB"] = inst.network->index().MemoryBytes() / 1e6;
  state.counters["network_MB"] = inst.network->MemoryBytes() / 1e6;
  state.counters["greedy_MB"] = summary.greedy_bytes / 1e6;
  state.counters["weights_s"] = summary.weights_seconds;
  state.counters["greedy_s"] = summary.greedy_seconds;
  state.counters["index_s"] = summary.index_seconds;
  state.counters["tried"] = summary.candidates_considered;
  state.counters["accepted"] = summary.candidates_accepted;
  state.counters["cpu_s"] = summary.cpu_seconds;
  state.counters["cpu_s_per_candidate"] =
      summary.candidates_considered > 0
          ? summary.greedy_cpu_seconds / summary.candidates_considered
          : 0.0;
  state.SetLabel(summary.BriefReport());
}
BENCHMARK(BM_BuildNetwork)
    ->Arg(20)
    ->Arg(100)
    ->ArgName("n")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// Decoding a snapshot rebuilds the index (one reverse Dijkstra per shape).
void BM_DecodeNetwork(benchmark::State& state) {
  const Instance& inst = Get(static_cast<int>(state.range(0)));
  const std::string bytes = EncodeNetwork(*inst.network);
  for (auto _ : state) {
    absl::StatusOr<Network> network = DecodeNetwork(bytes, inst.shapes);
    benchmark::DoNotOptimize(network);
  }
  state.counters["snapshot_MB"] = bytes.size() / 1e6;
}
BENCHMARK(BM_DecodeNetwork)
    ->Arg(20)
    ->Arg(100)
    ->ArgName("n")
    ->Unit(benchmark::kMillisecond);

void BM_EvaluateQuality(benchmark::State& state) {
  const Instance& inst = Get(static_cast<int>(state.range(0)));
  QualityReport report;
  for (auto _ : state) {
    absl::StatusOr<QualityReport> r =
        EvaluateQuality(*inst.network, inst.shapes, inst.sigma);
    if (r.ok()) report = *r;
  }
  state.SetLabel(report.BriefReport());
}
BENCHMARK(BM_EvaluateQuality)
    ->Arg(20)
    ->Arg(100)
    ->ArgName("n")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cmaps

BENCHMARK_MAIN();
