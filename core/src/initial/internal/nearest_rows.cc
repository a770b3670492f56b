// Register-blocked nearest-neighbour kernel (see nearest_rows.h).
#include "initial/internal/nearest_rows.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace cmaps::internal {
namespace {

constexpr int kPanel = 16;        // points per panel: two vectors of 8 floats
constexpr int kRows = 4;          // queries per micro-kernel: 8 accumulators
constexpr int kChunkPanels = 16;  // 256 points (100 KB at k = 100) stay in L2 while
                                  // every query passes over them
constexpr int kQueryBlock = 64;   // queries per OpenMP work item

typedef float Vec8 __attribute__((vector_size(32)));

// By pointer and reference, never by value: a 32-byte vector passed by value would
// change the calling convention between the two versions of the kernel.
inline void Load(const float* p, Vec8& v) { std::memcpy(&v, p, sizeof(v)); }

// Points in panels of kPanel: value d of point l of panel p at (p * k + d) * kPanel + l,
// padded with zero points of infinite norm (they never win).
struct PackedPoints {
  std::vector<float> panels;
  std::vector<float> norms;
  int num_panels = 0;
};

PackedPoints Pack(const RowMatrixXf& points) {
  const int64_t n = points.rows(), k = points.cols();
  PackedPoints out;
  out.num_panels = static_cast<int>((n + kPanel - 1) / kPanel);
  out.panels.assign(static_cast<size_t>(out.num_panels) * k * kPanel, 0.0f);
  out.norms.assign(static_cast<size_t>(out.num_panels) * kPanel,
                   std::numeric_limits<float>::infinity());
  for (int64_t t = 0; t < n; ++t) {
    const int64_t p = t / kPanel, l = t % kPanel;
    float norm = 0.0f;
    for (int64_t d = 0; d < k; ++d) {
      const float y = points(t, d);
      out.panels[(p * k + d) * kPanel + l] = y;
      norm += y * y;
    }
    out.norms[t] = norm;
  }
  return out;
}

// Folds the 16 scores of one query (two vectors) into its running minimum; the first
// index wins among equal scores, so the result does not depend on the blocking.
inline void Update(const Vec8& lo, const Vec8& hi, int first_index, float& best_value,
                   int& best_index) {
  float scores[kPanel];
  std::memcpy(scores, &lo, sizeof(lo));
  std::memcpy(scores + 8, &hi, sizeof(hi));
  float low = scores[0];
  for (int l = 1; l < kPanel; ++l) low = std::min(low, scores[l]);
  if (!(low < best_value)) return;
  for (int l = 0; l < kPanel; ++l) {
    if (scores[l] == low) {
      best_value = low;
      best_index = first_index + l;
      return;
    }
  }
}

// Queries [begin, end) of `queries` (rows of k floats, end - begin a multiple of kRows).
__attribute__((target_clones("arch=x86-64-v3", "default"))) void SearchBlock(
    const float* queries, int k, int begin, int end, const float* panels,
    const float* norms, int num_panels, float* best_value, int* best_index) {
  for (int c0 = 0; c0 < num_panels; c0 += kChunkPanels) {
    const int c1 = std::min(num_panels, c0 + kChunkPanels);
    for (int q = begin; q < end; q += kRows) {
      const float* x0 = queries + static_cast<int64_t>(q) * k;
      const float* x1 = x0 + k;
      const float* x2 = x1 + k;
      const float* x3 = x2 + k;
      for (int p = c0; p < c1; ++p) {
        const float* panel = panels + static_cast<int64_t>(p) * k * kPanel;
        Vec8 a0 = {}, b0 = {}, a1 = {}, b1 = {}, a2 = {}, b2 = {}, a3 = {}, b3 = {};
        for (int d = 0; d < k; ++d) {
          Vec8 lo, hi;
          Load(panel + d * kPanel, lo);
          Load(panel + d * kPanel + 8, hi);
          a0 += x0[d] * lo;
          b0 += x0[d] * hi;
          a1 += x1[d] * lo;
          b1 += x1[d] * hi;
          a2 += x2[d] * lo;
          b2 += x2[d] * hi;
          a3 += x3[d] * lo;
          b3 += x3[d] * hi;
        }
        Vec8 nlo, nhi;
        Load(norms + p * kPanel, nlo);
        Load(norms + p * kPanel + 8, nhi);
        const int first = p * kPanel;
        const Vec8 s0 = nlo - 2.0f * a0, t0 = nhi - 2.0f * b0;
        const Vec8 s1 = nlo - 2.0f * a1, t1 = nhi - 2.0f * b1;
        const Vec8 s2 = nlo - 2.0f * a2, t2 = nhi - 2.0f * b2;
        const Vec8 s3 = nlo - 2.0f * a3, t3 = nhi - 2.0f * b3;
        Update(s0, t0, first, best_value[q], best_index[q]);
        Update(s1, t1, first, best_value[q + 1], best_index[q + 1]);
        Update(s2, t2, first, best_value[q + 2], best_index[q + 2]);
        Update(s3, t3, first, best_value[q + 3], best_index[q + 3]);
      }
    }
  }
}

}  // namespace

std::vector<int> NearestRowsFloat(const RowMatrixXf& queries, const RowMatrixXf& points,
                                  int num_threads) {
  const int m = static_cast<int>(queries.rows());
  if (points.rows() == 0 || queries.cols() != points.cols())
    return std::vector<int>(m, -1);
  const int k = static_cast<int>(points.cols());
  const PackedPoints packed = Pack(points);
  // Queries padded with zero rows to a multiple of kRows.
  const int padded = (m + kRows - 1) / kRows * kRows;
  std::vector<float> rows(static_cast<size_t>(padded) * k, 0.0f);
  if (m > 0) std::memcpy(rows.data(), queries.data(), sizeof(float) * m * k);
  std::vector<float> best_value(padded, std::numeric_limits<float>::infinity());
  std::vector<int> best_index(padded, 0);
  const int blocks = (padded + kQueryBlock - 1) / kQueryBlock;
#pragma omp parallel for schedule(static) \
    num_threads(std::max(1, num_threads)) if (num_threads > 1 && blocks > 1)
  for (int b = 0; b < blocks; ++b) {
    const int begin = b * kQueryBlock;
    const int end = std::min(padded, begin + kQueryBlock);
    SearchBlock(rows.data(), k, begin, end, packed.panels.data(), packed.norms.data(),
                packed.num_panels, best_value.data(), best_index.data());
  }
  best_index.resize(m);
  return best_index;
}

}  // namespace cmaps::internal
