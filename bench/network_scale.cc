// The network stage alone (eq 14 weights, spanning tree, greedy of Sec. 5.3, query
// index) on the synthetic collections of network_bench, at any n: prints the build's
// summary, the greedy's memory and CPU, and a checksum of M_seed and of every phi_ij of
// the result, so that two builds of the code can be compared for the same network.
//
//   build/bench/network_scale --shapes 100 [--candidates K] [--relax]
//
// --candidates K stops the greedy after K candidates (default: all of them); --relax
// sets NetworkOptions::relax_cycle_bound. Run it under /usr/bin/time -v for the
// process's CPU and peak memory.
#include <cstdint>
#include <cstdio>

#include "bench_flags.h"
#include "cmaps/network/network.h"
#include "network_instance.h"

namespace {
constexpr char kProgram[] = "network_scale";

uint64_t Mix(uint64_t h, uint64_t v) { return (h ^ v) * 0x100000001B3ULL; }
}  // namespace

int main(int argc, char** argv) {
  const std::optional<cmaps::cli::ParsedFlags> flags = cmaps::bench::ParseBenchFlags(
      kProgram, argc, argv, {{"shapes", true}, {"candidates", true}, {"relax", false}});
  if (!flags) return 2;
  int n = 100, candidates = -1;
  if (!cmaps::bench::ReadInt(kProgram, *flags, "shapes", 3, 5000, &n) ||
      !cmaps::bench::ReadInt(kProgram, *flags, "candidates", -1, 1 << 30, &candidates)) {
    return 2;
  }
  cmaps::bench::Instance inst = cmaps::bench::MakeInstance(n);
  cmaps::NetworkOptions options;
  options.max_candidates = candidates;
  options.relax_cycle_bound = flags->Has("relax");
  cmaps::NetworkSummary summary;
  absl::StatusOr<cmaps::Network> network =
      cmaps::BuildNetwork(inst.shapes, inst.bases, inst.sigma, options, &summary);
  if (!network.ok()) {
    std::fprintf(stderr, "%s: %s\n", kProgram,
                 std::string(network.status().message()).c_str());
    return 1;
  }
  uint64_t seed_hash = 0xcbf29ce484222325ULL, map_hash = seed_hash;
  for (const cmaps::SeedPair& p : network->seed()) {
    seed_hash = Mix(Mix(Mix(seed_hash, p.base), p.shape), p.in_tree);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const absl::StatusOr<cmaps::PointMap> phi = network->MapSamples(i, j);
      for (int t : *phi) map_hash = Mix(map_hash, t + 1);
    }
  }
  std::printf("%s\n", summary.BriefReport().c_str());
  std::printf(
      "n %d, bases %d, candidates %d tried, %d accepted; greedy %.2f MB, %.2f s CPU "
      "(%.4f s per candidate); network stage %.2f s CPU, %.2f s wall\n",
      n, summary.num_bases, summary.candidates_considered, summary.candidates_accepted,
      summary.greedy_bytes / 1e6, summary.greedy_cpu_seconds,
      summary.candidates_considered > 0
          ? summary.greedy_cpu_seconds / summary.candidates_considered
          : 0.0,
      summary.cpu_seconds, summary.total_seconds);
  std::printf("checksums: M_seed %016llx, phi %016llx\n",
              static_cast<unsigned long long>(seed_hash),
              static_cast<unsigned long long>(map_hash));
  return 0;
}
