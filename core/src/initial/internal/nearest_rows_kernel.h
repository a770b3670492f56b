// The pieces that the brute-force and the pruned nearest-neighbour searches
// (nearest_rows.h) share: points packed in panels, the 4-query register-blocked scores
// of one panel, and the choice of the vector instructions. Both searches compute a
// score through PanelScores, so the score of a (query, point) pair is bit-identical in
// both, wherever the point sits in its panel.
#ifndef CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_KERNEL_H_
#define CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_KERNEL_H_

#include <cstring>
#include <vector>

#include "initial/internal/nearest_rows.h"

namespace cmaps::internal::kernel {

constexpr int kRows = 4;  // queries per micro-kernel: 8 accumulators

typedef float Vec8 __attribute__((vector_size(32)));
typedef float Vec16 __attribute__((vector_size(64)));

// By pointer and reference, never by value: a vector passed by value would change the
// calling convention between the versions of the kernel.
template <typename Vec>
inline void Load(const float* p, Vec& v) {
  std::memcpy(&v, p, sizeof(v));
}

// Points in panels of `panel` points: value d of point l of panel p at
// (p * k + d) * panel + l, padded with zero points of infinite norm (they never win).
struct PackedPoints {
  std::vector<float> panels;
  std::vector<float> norms;
  int panel = 0;
  int num_panels = 0;
};

// Rows `order` of `points` (all rows, in order, when `order` is null), packed.
PackedPoints Pack(const RowMatrixXf& points, int panel,
                  const std::vector<int>* order = nullptr);

// The vector instructions this CPU runs (chosen once): AVX-512 (16 floats per
// instruction, panels of 32 points), AVX2 + FMA (8, panels of 16) or the x86-64
// baseline (SSE2; 8-float vectors split in two, panels of 16).
enum class Simd { kBaseline, kAvx2, kAvx512 };
Simd BestSimd();
inline int PanelWidth(Simd simd) { return simd == Simd::kAvx512 ? 32 : 16; }

// The accumulators <x_i, y> of 4 consecutive query rows (from x0, k floats each)
// against one panel of 2 vectors of points, over dimensions [begin, end): acc[2 i] and
// acc[2 i + 1] for query i. Split into ranges or not, the same operations in the same
// order.
template <typename Vec>
__attribute__((always_inline)) inline void PanelProducts(const float* x0, int k,
                                                         const float* panel, int begin,
                                                         int end, Vec (&acc)[8]) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  constexpr int kPanel = 2 * kLanes;
  const float* x1 = x0 + k;
  const float* x2 = x1 + k;
  const float* x3 = x2 + k;
  Vec a0 = acc[0], b0 = acc[1], a1 = acc[2], b1 = acc[3];
  Vec a2 = acc[4], b2 = acc[5], a3 = acc[6], b3 = acc[7];
  for (int d = begin; d < end; ++d) {
    Vec lo, hi;
    Load(panel + d * kPanel, lo);
    Load(panel + d * kPanel + kLanes, hi);
    a0 += x0[d] * lo;
    b0 += x0[d] * hi;
    a1 += x1[d] * lo;
    b1 += x1[d] * hi;
    a2 += x2[d] * lo;
    b2 += x2[d] * hi;
    a3 += x3[d] * lo;
    b3 += x3[d] * hi;
  }
  acc[0] = a0, acc[1] = b0, acc[2] = a1, acc[3] = b1;
  acc[4] = a2, acc[5] = b2, acc[6] = a3, acc[7] = b3;
}

// The scores |y|^2 - 2 <x_i, y> from the accumulators of all k dimensions.
template <typename Vec>
__attribute__((always_inline)) inline void PanelScoresFromProducts(const float* norms,
                                                                   Vec (&acc)[8]) {
  constexpr int kLanes = sizeof(Vec) / sizeof(float);
  Vec nlo, nhi;
  Load(norms, nlo);
  Load(norms + kLanes, nhi);
  for (int i = 0; i < 4; ++i) {
    acc[2 * i] = nlo - 2.0f * acc[2 * i];
    acc[2 * i + 1] = nhi - 2.0f * acc[2 * i + 1];
  }
}

// The scores |y|^2 - 2 <x, y> of 4 consecutive query rows against one panel: s[2 i]
// and s[2 i + 1] for query i.
template <typename Vec>
__attribute__((always_inline)) inline void PanelScores(const float* x0, int k,
                                                       const float* panel,
                                                       const float* norms, Vec (&s)[8]) {
  for (Vec& v : s) v = Vec{};
  PanelProducts(x0, k, panel, 0, k, s);
  PanelScoresFromProducts(norms, s);
}

}  // namespace cmaps::internal::kernel

#endif  // CMAPS_INITIAL_INTERNAL_NEAREST_ROWS_KERNEL_H_
