#include "cmaps/network/cycle_errors.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "network/internal/quality_terms.h"

namespace cmaps {
namespace {

using network_internal::Cycle;
using network_internal::TermSum;

// The 3-cycles (start, b, c), all or a seeded uniform sample of `max_count`, sorted.
std::vector<Cycle> ThreeCyclesFrom(int n, int start, int max_count, uint64_t seed) {
  std::vector<Cycle> all;
  for (int b = 0; b < n; ++b) {
    for (int c = 0; c < n; ++c) {
      if (b != start && c != start && b != c) all.push_back({start, b, c});
    }
  }
  if (static_cast<int>(all.size()) > max_count) {
    std::mt19937_64 random(seed);
    std::shuffle(all.begin(), all.end(), random);
    all.resize(max_count);
    std::sort(all.begin(), all.end(), [](const Cycle& x, const Cycle& y) {
      return std::tie(x.b, x.c) < std::tie(y.b, y.c);
    });
  }
  return all;
}

}  // namespace

absl::StatusOr<std::vector<CycleError>> CycleErrorsFrom(const Network& network,
                                                        std::span<const Shape> shapes,
                                                        double sigma, int start,
                                                        int max_three_cycles,
                                                        uint64_t seed) {
  const int n = network.num_shapes();
  if (static_cast<int>(shapes.size()) != n) {
    return absl::InvalidArgumentError(
        absl::StrCat(shapes.size(), " shapes for a network of ", n));
  }
  if (start < 0 || start >= n) {
    return absl::InvalidArgumentError(absl::StrCat("shape ", start, " out of range"));
  }
  if (max_three_cycles < 0 || !(sigma > 0.0)) {
    return absl::InvalidArgumentError("max_three_cycles must be >= 0 and sigma > 0");
  }
  // phi_ij computed once for every pair a cycle needs.
  std::map<std::pair<int, int>, PointMap> maps;
  absl::Status failed;
  const network_internal::PhiView phi = [&](int i, int j) -> std::span<const int> {
    auto [it, inserted] = maps.try_emplace({i, j});
    if (inserted) {
      absl::StatusOr<PointMap> map = network.MapSamples(i, j);
      if (map.ok()) {
        it->second = *std::move(map);
      } else {
        failed = map.status();
        it->second.assign(shapes[i].num_samples(), kUnmapped);
      }
    }
    return it->second;
  };
  std::vector<Cycle> cycles;
  for (int b = 0; b < n; ++b) {
    if (b != start) cycles.push_back({start, b, -1});
  }
  for (const Cycle& c : ThreeCyclesFrom(n, start, max_three_cycles, seed)) {
    cycles.push_back(c);
  }
  std::vector<CycleError> errors;
  errors.reserve(cycles.size());
  for (const Cycle& c : cycles) {
    const TermSum terms = network_internal::EvaluateCycle(shapes, phi, c, sigma);
    CMAPS_RETURN_IF_ERROR(failed);
    CycleError error;
    error.shapes = c.c < 0 ? std::vector<int>{c.a, c.b} : std::vector<int>{c.a, c.b, c.c};
    error.mean = terms.mean();
    error.max = terms.max;
    error.unmapped = terms.unmapped;
    errors.push_back(std::move(error));
  }
  return errors;
}

}  // namespace cmaps
