// Construction of the model graph M_init from meshes (see initial_maps.h).
#include "cmaps/initial/initial_maps.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/initial/candidate_selection.h"

namespace cmaps {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double DescriptorDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = std::min(a.size(), b.size());
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = std::abs(a[i]) + std::abs(b[i]);
    if (s > 0) total += std::pow((a[i] - b[i]) / s, 2);
  }
  return total;
}

}  // namespace

absl::Status InitialMapOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(spectrum.Validate());
  CMAPS_RETURN_IF_ERROR(matcher.Validate());
  CMAPS_RETURN_IF_ERROR(extremity_matcher.Validate());
  if (all_pairs_max_shapes < 2 || all_pairs_max_shapes > 1000) {
    return absl::InvalidArgumentError("all_pairs_max_shapes must be in [2, 1000]");
  }
  if (num_neighbors < 1) return absl::InvalidArgumentError("num_neighbors must be >= 1");
  if (num_random_neighbors < 0) {
    return absl::InvalidArgumentError("num_random_neighbors must be >= 0");
  }
  if (shape_descriptor_size < 1) {
    return absl::InvalidArgumentError("shape_descriptor_size must be >= 1");
  }
  if (num_threads < 1 || num_threads > 1024) {
    return absl::InvalidArgumentError("num_threads must be in [1, 1024]");
  }
  return absl::OkStatus();
}

std::string InitialMapSummary::BriefReport() const {
  return absl::StrFormat(
      "initial maps: %d shapes, %d maps (%s), %d failed; spectra %.2f s (slowest "
      "eigensolve %.2f s), matching %.2f s; mean weight %.3f, mean distortion %.4f%s",
      num_shapes, num_maps, all_pairs ? "all pairs" : "kNN + MST", num_failed_pairs,
      spectrum_seconds, max_eigensolve_seconds, matching_seconds, mean_weight,
      mean_distortion,
      candidates_changed > 0
          ? absl::StrFormat("; %d pairs took another candidate", candidates_changed)
          : "");
}

Eigen::VectorXd ShapeDescriptor(const ShapeSpectrum& spectrum, int size) {
  const int available = std::max(0, spectrum.basis.size() - 1);
  const int n = std::min(size, available);
  return spectrum.basis.eigenvalues.segment(1, n);
}

std::vector<std::pair<int, int>> SelectPairs(
    const std::vector<Eigen::VectorXd>& shape_descriptors,
    const InitialMapOptions& options) {
  const int n = static_cast<int>(shape_descriptors.size());
  std::vector<std::pair<int, int>> pairs;
  if (n <= options.all_pairs_max_shapes) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j) pairs.emplace_back(i, j);
      }
    }
    return pairs;
  }
  Eigen::MatrixXd distance(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      distance(i, j) = DescriptorDistance(shape_descriptors[i], shape_descriptors[j]);
    }
  }
  std::set<std::pair<int, int>> edges;  // undirected, (min, max)
  const int k = std::min(options.num_neighbors, n - 1);
  for (int i = 0; i < n; ++i) {
    std::vector<int> order;
    for (int j = 0; j < n; ++j) {
      if (j != i) order.push_back(j);
    }
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
      return distance(i, a) < distance(i, b) ||
             (distance(i, a) == distance(i, b) && a < b);
    });
    for (int r = 0; r < k; ++r)
      edges.emplace(std::min(i, order[r]), std::max(i, order[r]));
  }
  // Random partners: long-range edges, so that no group of similar shapes hangs on a
  // few maps to the rest (a flip that the group's maps agree on would survive).
  std::mt19937_64 random(20121106);
  for (int i = 0; i < n; ++i) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j) {
      if (j != i && !edges.contains({std::min(i, j), std::max(i, j)}))
        others.push_back(j);
    }
    const int r = std::min<int>(options.num_random_neighbors, others.size());
    for (int d = 0; d < r; ++d) {  // partial Fisher-Yates: r distinct draws
      std::swap(others[d], others[d + random() % (others.size() - d)]);
      edges.emplace(std::min(i, others[d]), std::max(i, others[d]));
    }
  }
  // Prim's minimum spanning tree on the complete graph: connected by construction.
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<int> from(n, -1);
  std::vector<uint8_t> in_tree(n, 0);
  best[0] = 0.0;
  for (int step = 0; step < n; ++step) {
    int u = -1;
    for (int v = 0; v < n; ++v) {
      if (!in_tree[v] && (u < 0 || best[v] < best[u])) u = v;
    }
    in_tree[u] = 1;
    if (from[u] >= 0) edges.emplace(std::min(u, from[u]), std::max(u, from[u]));
    for (int v = 0; v < n; ++v) {
      if (!in_tree[v] && distance(u, v) < best[v]) {
        best[v] = distance(u, v);
        from[v] = u;
      }
    }
  }
  for (const auto& [a, b] : edges) {
    pairs.emplace_back(a, b);
    pairs.emplace_back(b, a);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

absl::StatusOr<std::vector<ShapeSpectrum>> ComputeSpectra(std::span<const Shape> shapes,
                                                          const SpectrumOptions& options,
                                                          int num_threads,
                                                          ProgressSink* progress) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  NullProgress null_progress;
  ProgressSink* sink = progress != nullptr ? progress : &null_progress;
  const int n = static_cast<int>(shapes.size());
  std::vector<ShapeSpectrum> spectra(n);
  std::vector<absl::Status> errors(n);
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  sink->BeginStage("spectra", n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(num_threads)
  for (int i = 0; i < n; ++i) {
    if (cancelled.load() || sink->Cancelled()) {
      cancelled.store(true);
      continue;
    }
    absl::StatusOr<ShapeSpectrum> spectrum = ComputeShapeSpectrum(shapes[i], options);
    if (spectrum.ok()) {
      spectra[i] = *std::move(spectrum);
    } else {
      errors[i] = spectrum.status();
    }
    const int finished = ++done;
#pragma omp critical(cmaps_initial_progress)
    sink->Advance(finished);
  }
  if (cancelled.load()) return absl::CancelledError("spectra cancelled");
  for (int i = 0; i < n; ++i) {
    if (!errors[i].ok()) {
      return absl::Status(errors[i].code(), absl::StrCat("shape ", shapes[i].name, ": ",
                                                         errors[i].message()));
    }
  }
  return spectra;
}

absl::StatusOr<ModelGraph> ComputeInitialMaps(std::span<const Shape> shapes,
                                              const InitialMapOptions& options,
                                              ProgressSink* progress,
                                              InitialMapSummary* summary,
                                              std::vector<ShapeSpectrum>* spectra_out) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (shapes.size() < 2) return absl::InvalidArgumentError("need at least 2 shapes");
  const auto start = std::chrono::steady_clock::now();
  CMAPS_ASSIGN_OR_RETURN(
      std::vector<ShapeSpectrum> spectra,
      ComputeSpectra(shapes, options.spectrum, options.num_threads, progress));
  const double spectrum_seconds = Seconds(start);
  InitialMapSummary local;
  absl::StatusOr<ModelGraph> graph =
      ComputeInitialMaps(shapes, spectra, options, progress, &local);
  local.spectrum_seconds = spectrum_seconds;
  for (const ShapeSpectrum& s : spectra) {
    local.max_eigensolve_seconds =
        std::max(local.max_eigensolve_seconds, s.basis.seconds);
  }
  if (summary != nullptr) *summary = local;
  if (spectra_out != nullptr && graph.ok()) *spectra_out = std::move(spectra);
  return graph;
}

namespace {

absl::Status CheckSpectra(std::span<const Shape> shapes,
                          std::span<const ShapeSpectrum> spectra,
                          const InitialMapOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (shapes.size() < 2) return absl::InvalidArgumentError("need at least 2 shapes");
  if (spectra.size() != shapes.size()) {
    return absl::InvalidArgumentError("one spectrum per shape is needed");
  }
  return absl::OkStatus();
}

using PairCandidates = absl::StatusOr<std::vector<PairwiseMatch>>;

// The order in which a pair's candidates go to the selection: the guided candidate
// nearest the unguided map (candidate 0) first, as the first choice. The unguided map
// is often wrong on whole limbs, but mostly right about left and right (its
// orientation term), so its nearest guided candidate is the likely one (SHREC'07 ant,
// 20 shapes: 0.189 against 0.218 when the selection starts from the unguided maps).
std::vector<int> CandidateOrder(const Shape& target,
                                const std::vector<PairwiseMatch>& candidates) {
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  if (candidates.size() < 2) return order;
  const auto distance = [&](int c) {
    return MapDistance(target, candidates[c].map, candidates[0].map);
  };
  int nearest = 1;
  for (int c = 2; c < static_cast<int>(candidates.size()); ++c) {
    if (distance(c) < distance(nearest)) nearest = c;
  }
  std::swap(order[0], order[nearest]);
  return order;
}

// Per pair: the chosen candidate (candidate_selection.h over the pairs that have
// candidates), or the pair's error.
std::vector<absl::StatusOr<PairwiseMatch>> ChooseCandidates(
    std::span<const Shape> shapes, const std::vector<std::pair<int, int>>& pairs,
    std::vector<PairCandidates>& candidates, InitialMapSummary& summary) {
  std::vector<std::pair<int, int>> matched;
  std::vector<std::vector<int>> orders;
  std::vector<std::vector<PointMap>> maps;
  for (size_t p = 0; p < pairs.size(); ++p) {
    if (!candidates[p].ok()) continue;
    matched.push_back(pairs[p]);
    orders.push_back(CandidateOrder(shapes[pairs[p].second], *candidates[p]));
    maps.emplace_back();
    for (const int c : orders.back()) maps.back().push_back((*candidates[p])[c].map);
  }
  const CandidateSelection selection = SelectConsistentCandidates(shapes, matched, maps);
  summary.candidates_changed = selection.changed;
  std::vector<absl::StatusOr<PairwiseMatch>> out;
  size_t next = 0;
  for (PairCandidates& pair : candidates) {
    if (!pair.ok()) {
      out.push_back(pair.status());
    } else {
      const int chosen = orders[next][selection.chosen[next]];
      ++next;
      out.push_back(std::move((*pair)[chosen]));
    }
  }
  return out;
}

// The candidates of the pair (i, j): the extremity candidates when `extremities` are
// given, else the one match (guided by `guide` when not empty). Only what the model
// graph keeps of each (map, weight, distortion) is kept: a functional map is 80 KB.
PairCandidates MatchPair(std::span<const Shape> shapes,
                         std::span<const ShapeSpectrum> spectra, int i, int j,
                         const std::vector<std::vector<int>>& extremities,
                         const PointMap& guide, const InitialMapOptions& options) {
  PairCandidates out = std::vector<PairwiseMatch>();
  if (!extremities.empty()) {
    out = MatchCandidatesByExtremities(shapes[i], spectra[i], extremities[i], shapes[j],
                                       spectra[j], extremities[j], options.matcher,
                                       options.extremity_matcher);
  } else if (absl::StatusOr<PairwiseMatch> match = MatchShapes(
                 shapes[i], spectra[i], shapes[j], spectra[j], options.matcher, guide);
             match.ok()) {
    out->push_back(*std::move(match));
  } else {
    out = match.status();
  }
  if (out.ok()) {
    for (PairwiseMatch& match : *out) {
      match.functional_map = Eigen::MatrixXd();
      match.vertex_images = std::vector<int>();
    }
  }
  return out;
}

// The matcher on `pairs`, in parallel; pair p guided by guides[p] when there are
// guides (MatchShapes), or by the shapes' extremities when options ask for them
// (extremity_matcher.h, then candidate_selection.h). The summary's all_pairs is the
// caller's.
absl::StatusOr<ModelGraph> MatchPairs(std::span<const Shape> shapes,
                                      std::span<const ShapeSpectrum> spectra,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      std::span<const PointMap* const> guides,
                                      const InitialMapOptions& options,
                                      ProgressSink* progress,
                                      InitialMapSummary* summary) {
  const int n = static_cast<int>(shapes.size());
  NullProgress null_progress;
  ProgressSink* sink = progress != nullptr ? progress : &null_progress;
  const auto start = std::chrono::steady_clock::now();
  const bool by_extremities = options.match_extremities && guides.empty();
  std::vector<std::vector<int>> extremities(by_extremities ? n : 0);
  for (size_t i = 0; i < extremities.size(); ++i) {
    extremities[i] = FindExtremities(shapes[i], options.extremity_matcher.extremities);
  }
  static const PointMap kNoGuide;
  const int num_pairs = static_cast<int>(pairs.size());
  std::vector<PairCandidates> candidates(num_pairs,
                                         PairCandidates(absl::UnknownError("not run")));
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  sink->BeginStage("initial maps", num_pairs);
#pragma omp parallel for schedule(dynamic, 1) num_threads(options.num_threads)
  for (int p = 0; p < num_pairs; ++p) {
    if (cancelled.load() || sink->Cancelled()) {
      cancelled.store(true);
      continue;
    }
    const auto [i, j] = pairs[p];
    candidates[p] = MatchPair(shapes, spectra, i, j, extremities,
                              guides.empty() ? kNoGuide : *guides[p], options);
    const int finished = ++done;
#pragma omp critical(cmaps_initial_progress)
    sink->Advance(finished);
  }
  if (cancelled.load()) return absl::CancelledError("initial maps cancelled");
  InitialMapSummary local;
  std::vector<absl::StatusOr<PairwiseMatch>> matches =
      ChooseCandidates(shapes, pairs, candidates, local);

  ModelGraph graph(n);
  const std::vector<int> samples_per_shape = SampleCounts(shapes);
  local.num_shapes = n;
  for (int p = 0; p < num_pairs; ++p) {
    const auto [i, j] = pairs[p];
    absl::Status status = matches[p].status();
    if (status.ok()) {
      InitialMap map;
      map.source = i;
      map.target = j;
      map.weight = matches[p]->weight;
      map.map = std::move(matches[p]->map);
      local.mean_weight += map.weight;
      local.mean_distortion += matches[p]->distortion;
      status = graph.AddMap(std::move(map), samples_per_shape);
    }
    if (!status.ok()) {
      ++local.num_failed_pairs;
      sink->Note(absl::StrCat("initial map ", shapes[i].name, " -> ", shapes[j].name,
                              " left out: ", status.ToString()));
    }
  }
  local.num_maps = static_cast<int>(graph.maps().size());
  if (local.num_maps > 0) {
    local.mean_weight /= local.num_maps;
    local.mean_distortion /= local.num_maps;
  }
  local.matching_seconds = Seconds(start);
  if (summary != nullptr) *summary = local;
  if (!graph.IsConnected()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the model graph is not connected: ", local.num_failed_pairs, " of ",
                     num_pairs, " pairs failed"));
  }
  return graph;
}

}  // namespace

absl::StatusOr<ModelGraph> ComputeInitialMaps(std::span<const Shape> shapes,
                                              std::span<const ShapeSpectrum> spectra,
                                              const InitialMapOptions& options,
                                              ProgressSink* progress,
                                              InitialMapSummary* summary) {
  CMAPS_RETURN_IF_ERROR(CheckSpectra(shapes, spectra, options));
  std::vector<Eigen::VectorXd> descriptors(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    descriptors[i] = ShapeDescriptor(spectra[i], options.shape_descriptor_size);
  }
  InitialMapSummary local;
  absl::StatusOr<ModelGraph> graph = MatchPairs(
      shapes, spectra, SelectPairs(descriptors, options), {}, options, progress, &local);
  local.all_pairs = static_cast<int>(shapes.size()) <= options.all_pairs_max_shapes;
  if (summary != nullptr) *summary = local;
  return graph;
}

absl::StatusOr<ModelGraph> ComputeGuidedInitialMaps(
    std::span<const Shape> shapes, std::span<const ShapeSpectrum> spectra,
    const ModelGraph& guide, const InitialMapOptions& options, ProgressSink* progress,
    InitialMapSummary* summary) {
  CMAPS_RETURN_IF_ERROR(CheckSpectra(shapes, spectra, options));
  if (guide.num_shapes() != static_cast<int>(shapes.size())) {
    return absl::InvalidArgumentError(
        "guide graph and shapes disagree on the shape count");
  }
  std::vector<std::pair<int, int>> pairs;
  std::vector<const PointMap*> guides;
  for (const InitialMap& map : guide.maps()) {
    pairs.emplace_back(map.source, map.target);
    guides.push_back(&map.map);
  }
  InitialMapSummary local;
  absl::StatusOr<ModelGraph> graph =
      MatchPairs(shapes, spectra, pairs, guides, options, progress, &local);
  const int n = static_cast<int>(shapes.size());
  local.all_pairs =
      static_cast<int64_t>(pairs.size()) == static_cast<int64_t>(n) * (n - 1);
  if (summary != nullptr) *summary = local;
  return graph;
}

}  // namespace cmaps
