// Register-blocked nearest-neighbour kernel (see nearest_rows.h).
#include "initial/internal/nearest_rows.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "initial/internal/nearest_rows_kernel.h"

namespace cmaps::internal {
namespace kernel {

PackedPoints Pack(const RowMatrixXf& points, int panel, const std::vector<int>* order) {
  const int64_t n = order ? static_cast<int64_t>(order->size()) : points.rows();
  const int64_t k = points.cols();
  PackedPoints out;
  out.panel = panel;
  out.num_panels = static_cast<int>((n + panel - 1) / panel);
  out.panels.assign(static_cast<size_t>(out.num_panels) * k * panel, 0.0f);
  out.norms.assign(static_cast<size_t>(out.num_panels) * panel,
                   std::numeric_limits<float>::infinity());
  for (int64_t t = 0; t < n; ++t) {
    const int64_t row = order ? (*order)[t] : t;
    const int64_t p = t / panel, l = t % panel;
    float norm = 0.0f;
    for (int64_t d = 0; d < k; ++d) {
      const float y = points(row, d);
      out.panels[(p * k + d) * panel + l] = y;
      norm += y * y;
    }
    out.norms[t] = norm;
  }
  return out;
}

Simd BestSimd() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq")) {
    return Simd::kAvx512;
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return Simd::kAvx2;
  }
#endif
  return Simd::kBaseline;
}

}  // namespace kernel

namespace {

using kernel::kRows;
using kernel::PackedPoints;
using kernel::Vec16;
using kernel::Vec8;

constexpr int kChunkPoints = 256;  // points (100 KB at k = 100) that stay in L2 while
                                   // every query passes over them
constexpr int kQueryBlock = 64;    // queries per OpenMP work item

// Folds the scores of one query (two vectors) into its running minimum; the first
// index wins among equal scores, so the result does not depend on the blocking.
template <typename Vec>
inline void Update(const Vec& lo, const Vec& hi, int first_index, float& best_value,
                   int& best_index) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  float scores[2 * kLanes];
  std::memcpy(scores, &lo, sizeof(lo));
  std::memcpy(scores + kLanes, &hi, sizeof(hi));
  float low = scores[0];
  for (int l = 1; l < 2 * kLanes; ++l) low = std::min(low, scores[l]);
  if (!(low < best_value)) return;
  for (int l = 0; l < 2 * kLanes; ++l) {
    if (scores[l] == low) {
      best_value = low;
      best_index = first_index + l;
      return;
    }
  }
}

// Queries [begin, end) of `queries` (rows of k floats, end - begin a multiple of
// kRows) against panels of 2 vectors of points.
template <typename Vec>
__attribute__((always_inline)) inline void SearchBlock(const float* queries, int k,
                                                       int begin, int end,
                                                       const PackedPoints& packed,
                                                       float* best_value,
                                                       int* best_index) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  constexpr int kPanel = 2 * kLanes;
  const int chunk_panels = std::max(1, kChunkPoints / kPanel);
  const float* panels = packed.panels.data();
  const float* norms = packed.norms.data();
  for (int c0 = 0; c0 < packed.num_panels; c0 += chunk_panels) {
    const int c1 = std::min(packed.num_panels, c0 + chunk_panels);
    for (int q = begin; q < end; q += kRows) {
      const float* x0 = queries + static_cast<int64_t>(q) * k;
      for (int p = c0; p < c1; ++p) {
        Vec s[8];
        kernel::PanelScores(x0, k, panels + static_cast<int64_t>(p) * k * kPanel,
                            norms + p * kPanel, s);
        const int first = p * kPanel;
        for (int i = 0; i < kRows; ++i) {
          Update(s[2 * i], s[2 * i + 1], first, best_value[q + i], best_index[q + i]);
        }
      }
    }
  }
}

// The three versions: AVX-512 (16 floats per vector, panels of 32 points), AVX2 + FMA
// (8 floats, panels of 16) and the x86-64 baseline (SSE2: the 8-float vectors split in
// two). Same arithmetic in each but for fused multiply-adds.
#if defined(__x86_64__)
__attribute__((target("arch=x86-64-v4"))) void SearchAvx512(const float* queries, int k,
                                                            int begin, int end,
                                                            const PackedPoints& packed,
                                                            float* best_value,
                                                            int* best_index) {
  SearchBlock<Vec16>(queries, k, begin, end, packed, best_value, best_index);
}
__attribute__((target("arch=x86-64-v3"))) void SearchAvx2(const float* queries, int k,
                                                          int begin, int end,
                                                          const PackedPoints& packed,
                                                          float* best_value,
                                                          int* best_index) {
  SearchBlock<Vec8>(queries, k, begin, end, packed, best_value, best_index);
}
#endif
void SearchBaseline(const float* queries, int k, int begin, int end,
                    const PackedPoints& packed, float* best_value, int* best_index) {
  SearchBlock<Vec8>(queries, k, begin, end, packed, best_value, best_index);
}

using SearchFunction = void (*)(const float*, int, int, int, const PackedPoints&, float*,
                                int*);

// The best version this CPU runs, and its panel width.
std::pair<SearchFunction, int> ChooseSearch() {
  const kernel::Simd simd = kernel::BestSimd();
#if defined(__x86_64__)
  if (simd == kernel::Simd::kAvx512) return {&SearchAvx512, 32};
  if (simd == kernel::Simd::kAvx2) return {&SearchAvx2, 16};
#endif
  return {&SearchBaseline, kernel::PanelWidth(simd)};
}

}  // namespace

std::vector<int> NearestRowsFloat(const RowMatrixXf& queries, const RowMatrixXf& points,
                                  int num_threads) {
  const int m = static_cast<int>(queries.rows());
  if (points.rows() == 0 || queries.cols() != points.cols())
    return std::vector<int>(m, -1);
  static const std::pair<SearchFunction, int> search = ChooseSearch();
  const int k = static_cast<int>(points.cols());
  const PackedPoints packed = kernel::Pack(points, search.second);
  // Queries padded with zero rows to a multiple of kRows.
  const int padded = (m + kRows - 1) / kRows * kRows;
  std::vector<float> rows(static_cast<size_t>(padded) * k, 0.0f);
  // Not for k == 0: both buffers are then empty and may be null, and memcpy from or to
  // a null pointer is undefined even for 0 bytes (UBSan: nonnull-attribute).
  if (m > 0 && k > 0) std::memcpy(rows.data(), queries.data(), sizeof(float) * m * k);
  std::vector<float> best_value(padded, std::numeric_limits<float>::infinity());
  std::vector<int> best_index(padded, 0);
  const int blocks = (padded + kQueryBlock - 1) / kQueryBlock;
#pragma omp parallel for schedule(static) \
    num_threads(std::max(1, num_threads)) if (num_threads > 1 && blocks > 1)
  for (int b = 0; b < blocks; ++b) {
    const int begin = b * kQueryBlock;
    const int end = std::min(padded, begin + kQueryBlock);
    search.first(rows.data(), k, begin, end, packed, best_value.data(),
                 best_index.data());
  }
  best_index.resize(m);
  return best_index;
}

}  // namespace cmaps::internal
