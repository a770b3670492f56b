// Exact nearest rows with cluster bounds (NearestRowsPruned, see nearest_rows.h).
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "initial/internal/nearest_rows.h"
#include "initial/internal/nearest_rows_kernel.h"

namespace cmaps::internal {
namespace {

using kernel::kRows;
using kernel::PackedPoints;
using kernel::Vec16;
using kernel::Vec8;

constexpr int kClusterPoints = 32;  // one AVX-512 panel, two AVX2 / baseline panels
constexpr int kGroupBlock = 16;     // groups of 4 queries per OpenMP work item
constexpr double kRoundoff = 0x1p-24;
// Measured on the dense maps' final searches (FAUST 5k and 12.5k vertices, k = 100;
// docs/RESULTS.md): clusters split and bounded in the first 12 dimensions, a panel's
// partial distances checked after 12, 24 and 48 dimensions.
constexpr int kLeadingDims = 12;
constexpr int kFirstCheckDims = 12;
constexpr int kMaxStages = 3;

// Reorders ids[0, count) so that every run of `size` consecutive ids (the last one may
// be shorter) holds rows near each other: recursive halving at the median of the
// projection onto the line through two far-apart rows (a cheap principal axis), the
// first half a multiple of `size`.
void SplitIntoClusters(const RowMatrixXf& rows, int size, int* ids, int count) {
  if (count <= size) return;
  const auto farthest = [&](int from) {
    int best = ids[0];
    float best_distance = -1.0f;
    for (int i = 0; i < count; ++i) {
      const float d = (rows.row(ids[i]) - rows.row(from)).squaredNorm();
      if (d > best_distance) best_distance = d, best = ids[i];
    }
    return best;
  };
  const int a = farthest(ids[0]);
  const int b = farthest(a);
  const Eigen::RowVectorXf axis = rows.row(b) - rows.row(a);
  std::vector<std::pair<float, int>> keyed(count);
  for (int i = 0; i < count; ++i) keyed[i] = {rows.row(ids[i]).dot(axis), ids[i]};
  const int left = ((count + size - 1) / size + 1) / 2 * size;
  std::nth_element(keyed.begin(), keyed.begin() + left, keyed.end());
  for (int i = 0; i < count; ++i) ids[i] = keyed[i].second;
  SplitIntoClusters(rows, size, ids, left);
  SplitIntoClusters(rows, size, ids + left, count - left);
}

// Ids 0..n-1 in cluster order.
std::vector<int> ClusterOrder(const RowMatrixXf& rows, int size) {
  std::vector<int> ids(rows.rows());
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  SplitIntoClusters(rows, size, ids.data(), static_cast<int>(ids.size()));
  return ids;
}

// The points in clusters of kClusterPoints consecutive packed points, with bounds in
// the leading dimensions.
struct Clusters {
  PackedPoints points;          // in cluster order
  std::vector<int> original;    // per packed point: its row in `points`; INT_MAX: padding
  std::vector<int> cluster_of;  // per row of `points`: its cluster
  int num_stages = 0;           // checks of partial distances
  int stage_dims[kMaxStages] = {};  // after the first stage_dims[s] dimensions
  std::vector<float> prefix_norms[kMaxStages];  // per packed point: |y|^2 of those
                                                // dimensions (infinite for padding)
  PackedPoints centres;        // one row per cluster, its first `leading` dimensions
  std::vector<double> radius;  // per cluster: max |y - centre| there, rounded up
  int count = 0;
  int leading = 0;        // dimensions of the centres
  double max_norm = 0.0;  // max |y|
};

Clusters MakeClusters(const RowMatrixXf& points, int panel) {
  Clusters out;
  const int n = static_cast<int>(points.rows()), k = static_cast<int>(points.cols());
  out.leading = std::min(k, kLeadingDims);
  for (int dims = kFirstCheckDims; dims < k && out.num_stages < kMaxStages; dims *= 2) {
    out.stage_dims[out.num_stages++] = dims;
  }
  const RowMatrixXf head = points.leftCols(out.leading);
  const std::vector<int> order = ClusterOrder(head, kClusterPoints);
  out.count = (n + kClusterPoints - 1) / kClusterPoints;
  out.points = kernel::Pack(points, panel, &order);
  out.original.assign(static_cast<size_t>(out.count) * kClusterPoints, INT_MAX);
  std::copy(order.begin(), order.end(), out.original.begin());
  out.cluster_of.resize(n);
  for (int t = 0; t < n; ++t) out.cluster_of[order[t]] = t / kClusterPoints;
  for (int s = 0; s < out.num_stages; ++s) {
    std::vector<float>& norms = out.prefix_norms[s];
    norms.assign(out.original.size(), std::numeric_limits<float>::infinity());
    for (int t = 0; t < n; ++t) {
      norms[t] = points.row(order[t]).head(out.stage_dims[s]).squaredNorm();
    }
  }
  RowMatrixXf centres(out.count, out.leading);
  out.radius.resize(out.count);
  for (int c = 0; c < out.count; ++c) {
    const int begin = c * kClusterPoints, end = std::min(n, begin + kClusterPoints);
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(out.leading);
    for (int t = begin; t < end; ++t) sum += head.row(order[t]).cast<double>();
    centres.row(c) = (sum / (end - begin)).cast<float>();
    const Eigen::RowVectorXd centre = centres.row(c).cast<double>();
    double radius = 0.0;
    for (int t = begin; t < end; ++t) {
      radius = std::max(radius, (head.row(order[t]).cast<double>() - centre).norm());
    }
    out.radius[c] = radius * (1.0 + 1e-9);
  }
  out.centres = kernel::Pack(centres, panel);
  for (int t = 0; t < n; ++t) {
    out.max_norm = std::max(out.max_norm, points.row(t).cast<double>().norm());
  }
  return out;
}

// Squared distances |x - c|^2, summed directly (relative rounding error below
// (k + 3) u, never the cancellation of |x|^2 - 2 <x, c> + |c|^2), of 4 consecutive
// query rows against one panel of centres: s[2 i], s[2 i + 1] for query i.
template <typename Vec>
__attribute__((always_inline)) inline void PanelDistances(const float* x0, int k,
                                                          const float* panel,
                                                          Vec (&s)[8]) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  constexpr int kPanel = 2 * kLanes;
  const float* x[kRows] = {x0, x0 + k, x0 + 2 * k, x0 + 3 * k};
  for (Vec& v : s) v = Vec{};
  for (int d = 0; d < k; ++d) {
    Vec lo, hi;
    kernel::Load(panel + d * kPanel, lo);
    kernel::Load(panel + d * kPanel + kLanes, hi);
    for (int i = 0; i < kRows; ++i) {
      const Vec u = x[i][d] - lo, v = x[i][d] - hi;
      s[2 * i] += u * u;
      s[2 * i + 1] += v * v;
    }
  }
}

// True when some lane of `lo` or `hi` is at most `limit`.
template <typename Vec>
__attribute__((always_inline)) inline bool AnyAtMost(const Vec& lo, const Vec& hi,
                                                     float limit) {
  const Vec bound = Vec{} + limit;
  const auto mask = (lo <= bound) | (hi <= bound);
  uint64_t words[sizeof(mask) / sizeof(uint64_t)];
  std::memcpy(words, &mask, sizeof(mask));
  uint64_t any = 0;
  for (const uint64_t w : words) any |= w;
  return any != 0;
}

// Folds one query's scores of a panel into its running minimum; among equal scores the
// smallest original index wins, as in NearestRowsFloat.
template <typename Vec>
__attribute__((always_inline)) inline void UpdateOriginal(const Vec& lo, const Vec& hi,
                                                          const int* original,
                                                          float& best_value,
                                                          int& best_index) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  if (!AnyAtMost(lo, hi, best_value)) return;
  float scores[2 * kLanes];
  std::memcpy(scores, &lo, sizeof(lo));
  std::memcpy(scores + kLanes, &hi, sizeof(hi));
  for (int l = 0; l < 2 * kLanes; ++l) {
    if (scores[l] < best_value || (scores[l] == best_value && original[l] < best_index)) {
      best_value = scores[l];
      best_index = original[l];
    }
  }
}

// Per-query state of a group: |x|^2 (of all dimensions and of those before each check),
// the float-rounding margin of its scores, and the bound that a lower bound of a
// squared distance must exceed for a point to be skipped: best score + |x|^2 + margin.
struct QueryBound {
  double norm2 = 0.0;
  double prefix_norm2[kMaxStages] = {};  // of the dimensions before each check
  double margin = 0.0;
  double bound = std::numeric_limits<double>::infinity();
};

// True when some point of the panel may beat some query's best: from the products of
// the dimensions before check `stage`, the partial squared distances |x - y|^2 there
// (never above the full ones) against the queries' bounds.
template <typename Vec>
__attribute__((always_inline)) inline bool PanelMayWin(const Vec (&acc)[8],
                                                       const float* prefix_norms,
                                                       const QueryBound (&query)[kRows],
                                                       int stage) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  Vec nlo, nhi;
  kernel::Load(prefix_norms, nlo);
  kernel::Load(prefix_norms + kLanes, nhi);
  for (int i = 0; i < kRows; ++i) {
    const float room =
        static_cast<float>(std::min(query[i].bound - query[i].prefix_norm2[stage], 3e38));
    const Vec lo = nlo - 2.0f * acc[2 * i], hi = nhi - 2.0f * acc[2 * i + 1];
    if (AnyAtMost(lo, hi, room)) return true;
  }
  return false;
}

// The distances of one group of 4 queries (from x0) to the points of cluster c, in
// stages: a panel whose partial distances show that it holds no winner for any of the
// queries is left unfinished. Folds the scores into best_value / best_index (of the 4
// queries) and updates the queries' bounds. Returns the number of panels finished.
template <typename Vec>
__attribute__((always_inline)) inline int64_t EvaluateCluster(
    const float* x0, int k, int c, const Clusters& clusters, QueryBound (&query)[kRows],
    float* best_value, int* best_index) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  constexpr int kPanel = 2 * kLanes;
  constexpr int kClusterPanels = kClusterPoints / kPanel;
  int64_t finished = 0;
  for (int p = c * kClusterPanels; p < (c + 1) * kClusterPanels; ++p) {
    const float* panel =
        clusters.points.panels.data() + static_cast<int64_t>(p) * k * kPanel;
    Vec s[8] = {};
    int done = 0;
    bool may_win = true;
    for (int st = 0; st < clusters.num_stages && may_win; ++st) {
      kernel::PanelProducts(x0, k, panel, done, clusters.stage_dims[st], s);
      done = clusters.stage_dims[st];
      may_win = PanelMayWin(s, clusters.prefix_norms[st].data() + p * kPanel, query, st);
    }
    if (!may_win) continue;
    ++finished;
    kernel::PanelProducts(x0, k, panel, done, k, s);
    kernel::PanelScoresFromProducts(clusters.points.norms.data() + p * kPanel, s);
    for (int i = 0; i < kRows; ++i) {
      UpdateOriginal(s[2 * i], s[2 * i + 1], clusters.original.data() + p * kPanel,
                     best_value[i], best_index[i]);
    }
  }
  for (int i = 0; i < kRows; ++i) {
    query[i].bound = best_value[i] + query[i].norm2 + query[i].margin;
  }
  return finished;
}

// Per group of 4 queries: its squared distances to the centres in the leading
// dimensions.
struct GroupScratch {
  std::vector<float> queries;   // the group's leading dimensions
  std::vector<float> distance;  // per query, per centre (panel-padded)
};

// True when cluster c (centre distances `distance`, row stride `stride`, radius r) may
// hold a point within sqrt(bound) of one of the queries: some |x - c| - r <=
// reach = sqrt(bound), tested as shrink |x - c|^2 <= (r + reach)^2 (a computed
// |x - c|^2 is at most 1 / shrink times the true one).
inline bool ClusterNeeded(const float* distance, int stride, int c, double radius,
                          const double (&reach)[kRows], double shrink) {
  for (int i = 0; i < kRows; ++i) {
    const double limit = radius + reach[i];
    if (distance[i * stride + c] * shrink <= limit * limit) return true;
  }
  return false;
}

// The squared distances of a group of 4 queries (from x0) to every centre, in the
// leading dimensions, into scratch.distance.
template <typename Vec>
__attribute__((always_inline)) inline void CentreDistances(const float* x0, int k,
                                                           const Clusters& clusters,
                                                           GroupScratch& scratch) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  constexpr int kPanel = 2 * kLanes;
  const int leading = clusters.leading;
  const int stride = clusters.centres.num_panels * kPanel;
  scratch.queries.resize(static_cast<size_t>(kRows) * leading);
  scratch.distance.resize(static_cast<size_t>(kRows) * stride);
  for (int i = 0; i < kRows; ++i) {
    std::memcpy(&scratch.queries[i * leading], x0 + i * k, sizeof(float) * leading);
  }
  for (int p = 0; p < clusters.centres.num_panels; ++p) {
    Vec s[8];
    PanelDistances(
        scratch.queries.data(), leading,
        clusters.centres.panels.data() + static_cast<int64_t>(p) * leading * kPanel, s);
    for (int i = 0; i < kRows; ++i) {
      std::memcpy(&scratch.distance[i * stride + p * kPanel], &s[2 * i], sizeof(Vec));
      std::memcpy(&scratch.distance[i * stride + p * kPanel + kLanes], &s[2 * i + 1],
                  sizeof(Vec));
    }
  }
}

// Groups [begin, end) of 4 query rows each against the clusters; returns the number of
// (group, cluster) pairs whose distances were computed (in part or in full) and adds
// the panels finished to `finished`.
template <typename Vec>
__attribute__((always_inline)) inline int64_t SearchGroups(
    const float* rows, int k, int begin, int end, const Clusters& clusters,
    float* best_value, int* best_index, int64_t* finished) {
  const int count = clusters.count;
  GroupScratch scratch;
  std::vector<std::pair<float, int>> order;  // clusters to evaluate, nearest first
  const int stride = clusters.centres.num_panels * 2 * int{sizeof(Vec) / sizeof(float)};
  // A computed |x - c|^2 is at most (1 + (leading + 3) u) times the true one.
  const double shrink = 1.0 - (clusters.leading + 4) * kRoundoff;
  int64_t evaluated = 0;
  for (int g = begin; g < end; ++g) {
    const int q = g * kRows;
    const float* x0 = rows + static_cast<int64_t>(q) * k;
    QueryBound query[kRows];
    for (int i = 0; i < kRows; ++i) {
      const Eigen::Map<const Eigen::RowVectorXf> x(x0 + i * k, k);
      query[i].norm2 = x.cast<double>().squaredNorm();
      for (int st = 0; st < clusters.num_stages; ++st) {
        query[i].prefix_norm2[st] =
            x.head(clusters.stage_dims[st]).cast<double>().squaredNorm();
      }
      // Score error below (k + 3) u (|y|^2 + 2 |x| |y|) for |y| <= max_norm (the
      // partial distances' too); twice that.
      const double scale = std::sqrt(query[i].norm2) + clusters.max_norm;
      query[i].margin = 2.0 * (k + 3) * kRoundoff * scale * scale;
    }
    CentreDistances<Vec>(x0, k, clusters, scratch);
    // First the clusters of the previous group's nearest points (queries in cluster
    // order: near these ones) and each query's nearest centre, for tight bounds early;
    // then every other cluster that may hold a winner, nearest centre first.
    // (No lambda here: its body would be compiled for the default target, with other
    // rounding than this version's fused multiply-adds.)
    const float* distance = scratch.distance.data();
    int seeds[2 * kRows];
    int num_seeds = 0;
    for (int j = g > begin ? 0 : kRows; j < 2 * kRows; ++j) {
      int c;
      if (j < kRows) {
        c = clusters.cluster_of[best_index[q - kRows + j]];
      } else {
        const float* row = distance + (j - kRows) * stride;
        c = static_cast<int>(std::min_element(row, row + count) - row);
      }
      if (std::find(seeds, seeds + num_seeds, c) != seeds + num_seeds) continue;
      seeds[num_seeds++] = c;
      *finished +=
          EvaluateCluster<Vec>(x0, k, c, clusters, query, best_value + q, best_index + q);
      ++evaluated;
    }
    double reach[kRows];
    for (int i = 0; i < kRows; ++i) reach[i] = std::sqrt(query[i].bound);
    order.clear();
    for (int c = 0; c < count; ++c) {
      if (!ClusterNeeded(distance, stride, c, clusters.radius[c], reach, shrink) ||
          std::find(seeds, seeds + num_seeds, c) != seeds + num_seeds) {
        continue;
      }
      float nearest = distance[c];
      for (int i = 1; i < kRows; ++i)
        nearest = std::min(nearest, distance[i * stride + c]);
      order.emplace_back(nearest, c);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [nearest, c] : order) {
      if (!ClusterNeeded(distance, stride, c, clusters.radius[c], reach, shrink))
        continue;
      *finished +=
          EvaluateCluster<Vec>(x0, k, c, clusters, query, best_value + q, best_index + q);
      ++evaluated;
      for (int i = 0; i < kRows; ++i) reach[i] = std::sqrt(query[i].bound);
    }
  }
  return evaluated;
}

#if defined(__x86_64__)
__attribute__((target("arch=x86-64-v4"))) int64_t SearchAvx512(
    const float* rows, int k, int begin, int end, const Clusters& clusters,
    float* best_value, int* best_index, int64_t* finished) {
  return SearchGroups<Vec16>(rows, k, begin, end, clusters, best_value, best_index,
                             finished);
}
__attribute__((target("arch=x86-64-v3"))) int64_t SearchAvx2(
    const float* rows, int k, int begin, int end, const Clusters& clusters,
    float* best_value, int* best_index, int64_t* finished) {
  return SearchGroups<Vec8>(rows, k, begin, end, clusters, best_value, best_index,
                            finished);
}
#endif
int64_t SearchBaseline(const float* rows, int k, int begin, int end,
                       const Clusters& clusters, float* best_value, int* best_index,
                       int64_t* finished) {
  return SearchGroups<Vec8>(rows, k, begin, end, clusters, best_value, best_index,
                            finished);
}

using SearchFunction = int64_t (*)(const float*, int, int, int, const Clusters&, float*,
                                   int*, int64_t*);

SearchFunction ChooseSearch(kernel::Simd simd) {
#if defined(__x86_64__)
  if (simd == kernel::Simd::kAvx512) return &SearchAvx512;
  if (simd == kernel::Simd::kAvx2) return &SearchAvx2;
#endif
  return &SearchBaseline;
}

}  // namespace

std::vector<int> NearestRowsPruned(const RowMatrixXf& queries, const RowMatrixXf& points,
                                   int num_threads, PrunedSearchStats* stats) {
  if (stats) *stats = {};
  const int m = static_cast<int>(queries.rows());
  // Values up to 1e15 keep every sum of squares finite in float (k below 1e8).
  const auto tame = [](const RowMatrixXf& rows) {
    int bad = 0;
    for (Eigen::Index i = 0; i < rows.size(); ++i) {
      bad |= !(std::abs(rows.data()[i]) <= 1e15f);
    }
    return bad == 0;
  };
  if (points.rows() <= kClusterPoints || queries.cols() != points.cols() ||
      points.cols() == 0 || !tame(points) || !tame(queries)) {
    return NearestRowsFloat(queries, points, num_threads);
  }
  static const kernel::Simd simd = kernel::BestSimd();
  static const SearchFunction search = ChooseSearch(simd);
  const int k = static_cast<int>(points.cols());
  const Clusters clusters = MakeClusters(points, kernel::PanelWidth(simd));
  // Queries in groups of 4 near each other, padded with copies of the last one.
  const std::vector<int> query_order =
      ClusterOrder(queries.leftCols(clusters.leading), kRows);
  const int groups = (m + kRows - 1) / kRows;
  std::vector<float> rows(static_cast<size_t>(groups) * kRows * k);
  for (int r = 0; r < groups * kRows; ++r) {
    const int from = query_order[std::min(r, m - 1)];
    std::memcpy(&rows[static_cast<size_t>(r) * k], queries.row(from).data(),
                sizeof(float) * k);
  }
  std::vector<float> best_value(groups * kRows, std::numeric_limits<float>::infinity());
  std::vector<int> best_index(groups * kRows, 0);
  const int blocks = (groups + kGroupBlock - 1) / kGroupBlock;
  int64_t evaluated = 0, finished = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : evaluated, finished) \
    num_threads(std::max(1, num_threads)) if (num_threads > 1 && blocks > 1)
  for (int b = 0; b < blocks; ++b) {
    const int begin = b * kGroupBlock;
    const int end = std::min(groups, begin + kGroupBlock);
    evaluated += search(rows.data(), k, begin, end, clusters, best_value.data(),
                        best_index.data(), &finished);
  }
  std::vector<int> out(m);
  for (int r = 0; r < m; ++r) out[query_order[r]] = best_index[r];
  if (stats) {
    stats->clusters = clusters.count;
    stats->pairs = static_cast<int64_t>(groups) * clusters.count;
    stats->pairs_evaluated = evaluated;
    stats->panels_finished = finished;
  }
  return out;
}

}  // namespace cmaps::internal
