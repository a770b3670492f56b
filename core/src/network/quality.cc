// EvaluateQuality / EvaluateMapQuality: eqs 16-17 and the Table 1 statistics.
#include "cmaps/network/quality.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/network/network.h"
#include "network/internal/quality_terms.h"

namespace cmaps {

using network_internal::ChooseCycles;
using network_internal::Cycle;
using network_internal::TermSum;

namespace {

// phi_ij for i != j: a view of the caller's map, or of *scratch where it was computed.
using MapFetch =
    std::function<absl::StatusOr<std::span<const int>>(int i, int j, PointMap* scratch)>;

// Eq 17's per-map sums, each map fetched once and dropped after use (in parallel: one
// map per thread at a time).
absl::StatusOr<std::vector<TermSum>> MapSums(std::span<const Shape> shapes,
                                             const std::vector<KnnGraph>& knn,
                                             double sigma, bool parallel,
                                             const MapFetch& fetch) {
  const int n = static_cast<int>(shapes.size());
  std::vector<TermSum> map_sums(static_cast<size_t>(n) * n);
  std::vector<absl::Status> status(map_sums.size());
#pragma omp parallel for schedule(dynamic, 4) if (parallel)
  for (int ij = 0; ij < n * n; ++ij) {
    const int i = ij / n, j = ij % n;
    if (i == j) continue;
    PointMap scratch;
    const absl::StatusOr<std::span<const int>> phi = fetch(i, j, &scratch);
    if (!phi.ok()) {
      status[ij] = phi.status();
      continue;
    }
    map_sums[ij] = network_internal::NeighborTerms(shapes[i].distances, knn[i],
                                                   shapes[j].distances, *phi, sigma);
  }
  for (const absl::Status& s : status) CMAPS_RETURN_IF_ERROR(s);
  return map_sums;
}

// The maps the sampled cycles go through (at most 2 + 3 per cycle, whatever n is),
// fetched once each, as a PhiView.
class CycleMaps {
 public:
  static absl::StatusOr<CycleMaps> Fetch(int n, const std::vector<Cycle>& two,
                                         const std::vector<Cycle>& three, bool parallel,
                                         const MapFetch& fetch) {
    CycleMaps maps;
    maps.n_ = n;
    for (const std::vector<Cycle>* cycles : {&two, &three}) {
      for (const Cycle& c : *cycles) {
        const int last = c.c < 0 ? c.b : c.c;
        maps.keys_.push_back(int64_t{c.a} * n + c.b);
        if (c.c >= 0) maps.keys_.push_back(int64_t{c.b} * n + c.c);
        maps.keys_.push_back(int64_t{last} * n + c.a);
      }
    }
    std::sort(maps.keys_.begin(), maps.keys_.end());
    maps.keys_.erase(std::unique(maps.keys_.begin(), maps.keys_.end()), maps.keys_.end());
    maps.maps_.resize(maps.keys_.size());
    std::vector<absl::Status> status(maps.keys_.size());
#pragma omp parallel for schedule(dynamic, 8) if (parallel)
    for (size_t k = 0; k < maps.keys_.size(); ++k) {
      const int i = static_cast<int>(maps.keys_[k] / n),
                j = static_cast<int>(maps.keys_[k] % n);
      PointMap scratch;
      const absl::StatusOr<std::span<const int>> phi = fetch(i, j, &scratch);
      if (!phi.ok()) {
        status[k] = phi.status();
        continue;
      }
      maps.maps_[k].assign(phi->begin(), phi->end());
    }
    for (const absl::Status& s : status) CMAPS_RETURN_IF_ERROR(s);
    return maps;
  }
  std::span<const int> operator()(int i, int j) const {
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), int64_t{i} * n_ + j);
    return maps_[it - keys_.begin()];
  }

 private:
  int n_ = 0;
  std::vector<int64_t> keys_;  // i * n + j, sorted
  std::vector<PointMap> maps_;
};

// Eqs 16-17 and the Table 1 statistics over maps given by `fetch` (inputs checked).
absl::StatusOr<QualityReport> Evaluate(std::span<const Shape> shapes, double sigma,
                                       const QualityOptions& options, bool parallel,
                                       const MapFetch& fetch) {
  const int n = static_cast<int>(shapes.size());
  std::vector<KnnGraph> knn(n);
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (int i = 0; i < n; ++i) knn[i] = KnnGraph(shapes[i].distances, options.neighbors);
  CMAPS_ASSIGN_OR_RETURN(const std::vector<TermSum> map_sums,
                         MapSums(shapes, knn, sigma, parallel, fetch));
  int64_t total_two = 0, total_three = 0;
  const std::vector<Cycle> two =
      ChooseCycles(n, 2, options.max_sampled_cycles, options.seed, &total_two);
  const std::vector<Cycle> three =
      ChooseCycles(n, 3, options.max_sampled_cycles, options.seed, &total_three);
  CMAPS_ASSIGN_OR_RETURN(const CycleMaps cycle_maps,
                         CycleMaps::Fetch(n, two, three, parallel, fetch));
  const network_internal::PhiView view = [&](int i, int j) { return cycle_maps(i, j); };
  std::vector<TermSum> two_sums(two.size()), three_sums(three.size());
#pragma omp parallel for schedule(dynamic, 16) if (parallel)
  for (size_t k = 0; k < two.size(); ++k) {
    two_sums[k] = network_internal::EvaluateCycle(shapes, view, two[k], sigma);
  }
#pragma omp parallel for schedule(dynamic, 16) if (parallel)
  for (size_t k = 0; k < three.size(); ++k) {
    three_sums[k] = network_internal::EvaluateCycle(shapes, view, three[k], sigma);
  }
  return network_internal::Aggregate(n, map_sums, two, two_sums, three, three_sums,
                                     total_two, total_three, sigma);
}

}  // namespace

absl::Status QualityOptions::Validate() const {
  if (neighbors < 1) return absl::InvalidArgumentError("neighbors must be >= 1");
  if (max_sampled_cycles < 1) {
    return absl::InvalidArgumentError("max_sampled_cycles must be >= 1");
  }
  return absl::OkStatus();
}

std::string QualityReport::BriefReport() const {
  return absl::StrFormat(
      "quality (units of sigma = %.4g): nb mean %.3f max %.3f (eq 17: %.3f, map mean "
      "%.3f, %d maps); cycle mean %.3f max %.3f (eq 16: %.3f; %d of %d 2-cycles, %d of "
      "%d 3-cycles%s)",
      sigma, neighbor.mean, neighbor.max, qual_nb, mean_map_nb, num_maps, cycle.mean,
      cycle.max, qual_cycle, num_two_cycles, total_two_cycles, num_three_cycles,
      total_three_cycles, cycles_sampled ? ", sampled" : "");
}

absl::StatusOr<QualityReport> EvaluateMapQuality(std::span<const Shape> shapes,
                                                 const std::vector<std::vector<int>>& phi,
                                                 double sigma,
                                                 const QualityOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(shapes.size());
  if (n == 0) return absl::InvalidArgumentError("no shape");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    return absl::InvalidArgumentError("sigma must be finite and > 0");
  }
  if (phi.size() != static_cast<size_t>(n) * n) {
    return absl::InvalidArgumentError(
        absl::StrCat("want ", n * n, " maps, got ", phi.size()));
  }
  for (int i = 0; i < n; ++i) {
    const int mi = static_cast<int>(shapes[i].distances.rows());
    if (mi < 1 || shapes[i].distances.cols() != mi) {
      return absl::InvalidArgumentError(absl::StrCat("shape ", i, ": bad distances"));
    }
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const std::vector<int>& m = phi[static_cast<size_t>(i) * n + j];
      const int mj = static_cast<int>(shapes[j].distances.rows());
      if (static_cast<int>(m.size()) != mi) {
        return absl::InvalidArgumentError(
            absl::StrCat("phi_", i, "_", j, " has ", m.size(), " entries, want ", mi));
      }
      for (int t : m) {
        if (t != kUnmapped && (t < 0 || t >= mj)) {
          return absl::InvalidArgumentError(
              absl::StrCat("phi_", i, "_", j, " has image ", t, " outside S_", j));
        }
      }
    }
  }
  int64_t work = 0;
  for (const Shape& s : shapes) work += s.distances.rows();
  const MapFetch fetch = [&](int i, int j,
                             PointMap*) -> absl::StatusOr<std::span<const int>> {
    return std::span<const int>(phi[static_cast<size_t>(i) * n + j]);
  };
  return Evaluate(shapes, sigma, options, work * n >= (int64_t{1} << 14), fetch);
}

absl::StatusOr<QualityReport> EvaluateQuality(const Network& network,
                                              std::span<const Shape> shapes, double sigma,
                                              const QualityOptions& options) {
  const int n = network.num_shapes();
  if (static_cast<int>(shapes.size()) != n) {
    return absl::InvalidArgumentError(
        absl::StrCat("network has ", n, " shapes, ", shapes.size(), " given"));
  }
  for (int i = 0; i < n; ++i) {
    if (shapes[i].distances.rows() != network.num_samples(i)) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape ", i, " does not have the network's sample count"));
    }
  }
  // phi_ij one at a time (MapSamples), never all n^2 of them at once.
  const MapFetch fetch = [&](int i, int j,
                             PointMap* scratch) -> absl::StatusOr<std::span<const int>> {
    CMAPS_ASSIGN_OR_RETURN(*scratch, network.MapSamples(i, j));
    return std::span<const int>(*scratch);
  };
  const bool parallel =
      static_cast<int64_t>(network.index().layout().num_vertices()) * n >=
      (int64_t{1} << 14);
  return Evaluate(shapes, sigma, options, parallel, fetch);
}

}  // namespace cmaps
