// EvaluateQuality / EvaluateMapQuality: eqs 16-17 and the Table 1 statistics.
#include "cmaps/network/quality.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/network/network.h"
#include "network/internal/quality_terms.h"

namespace cmaps {

using network_internal::ChooseCycles;
using network_internal::Cycle;
using network_internal::TermSum;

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
  const bool parallel = work * n >= (int64_t{1} << 14);
  std::vector<KnnGraph> knn(n);
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (int i = 0; i < n; ++i) knn[i] = KnnGraph(shapes[i].distances, options.neighbors);
  std::vector<TermSum> map_sums(static_cast<size_t>(n) * n);
#pragma omp parallel for schedule(dynamic, 4) if (parallel)
  for (int ij = 0; ij < n * n; ++ij) {
    const int i = ij / n, j = ij % n;
    if (i == j) continue;
    map_sums[ij] = network_internal::NeighborTerms(shapes[i].distances, knn[i],
                                                   shapes[j].distances, phi[ij], sigma);
  }
  const network_internal::PhiView view = [&](int i, int j) {
    return std::span<const int>(phi[static_cast<size_t>(i) * n + j]);
  };
  int64_t total_two = 0, total_three = 0;
  const std::vector<Cycle> two =
      ChooseCycles(n, 2, options.max_sampled_cycles, options.seed, &total_two);
  const std::vector<Cycle> three =
      ChooseCycles(n, 3, options.max_sampled_cycles, options.seed, &total_three);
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
  // All phi_ij materialised: n^2 M ints, transient.
  std::vector<std::vector<int>> phi(static_cast<size_t>(n) * n);
  std::vector<absl::Status> status(phi.size());
  const bool parallel =
      static_cast<int64_t>(network.index().layout().num_vertices()) * n >=
      (int64_t{1} << 14);
#pragma omp parallel for schedule(dynamic, 8) if (parallel)
  for (int ij = 0; ij < n * n; ++ij) {
    absl::StatusOr<PointMap> m = network.MapSamples(ij / n, ij % n);
    if (m.ok()) {
      phi[ij] = *std::move(m);
    } else {
      status[ij] = m.status();
    }
  }
  for (const absl::Status& s : status) {
    if (!s.ok()) return s;
  }
  return EvaluateMapQuality(shapes, phi, sigma, options);
}

}  // namespace cmaps
