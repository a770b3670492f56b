// Sparse evaluation of eq 6 and its gradient (see neighbor_objective.h).
#include "sync/internal/neighbor_objective.h"

#include <omp.h>

#include <algorithm>
#include <span>

namespace cmaps::sync_internal {

SourceEdges BuildSourceEdges(const KnnGraph& knn, const Eigen::MatrixXf& distances) {
  const int m = knn.num_points();
  // Directed edges listed at their smaller end; the count of {s, s'} is w(s, s').
  std::vector<std::vector<int>> upper(m);
  for (int s = 0; s < m; ++s) {
    for (int t : knn.neighbors(s)) {
      if (t < 0 || t >= m || t == s) continue;
      upper[std::min(s, t)].push_back(std::max(s, t));
    }
  }
  SourceEdges edges;
  std::vector<std::vector<int64_t>> incoming(m);
  for (int s = 0; s < m; ++s) {
    std::vector<int>& list = upper[s];
    std::sort(list.begin(), list.end());
    for (size_t i = 0; i < list.size();) {
      size_t j = i;
      while (j < list.size() && list[j] == list[i]) ++j;
      incoming[list[i]].push_back(static_cast<int64_t>(edges.upper.size()));
      edges.lower.push_back(s);
      edges.upper.push_back(list[i]);
      edges.weight.push_back(static_cast<double>(j - i));
      edges.distance.push_back(distances(s, list[i]));
      i = j;
    }
    edges.offsets.push_back(static_cast<int64_t>(edges.upper.size()));
  }
  for (int s = 0; s < m; ++s) {
    edges.incoming.insert(edges.incoming.end(), incoming[s].begin(), incoming[s].end());
    edges.incoming_offsets.push_back(static_cast<int64_t>(edges.incoming.size()));
  }
  return edges;
}

namespace {

// Scratch space of one thread.
struct Workspace {
  std::vector<int> slot_of_target;  // M_T, -1 or the column of a target in `local`
  std::vector<int> union_ids;       // targets of all upper neighbours' supports
  std::vector<int> positions;       // columns in `local` of one neighbour's support
  std::vector<float> local;         // d_T(t_i, union_ids[q]) at [q * rows + i]
  std::vector<float> block;         // kernel block of one edge, column-major
};

// d_T(supp(s), U) for the union U of the supports of the upper neighbours of s, read
// once per row rather than once per edge (neighbouring rows have overlapping supports,
// and these scattered reads are what the evaluation waits for).
void GatherLocalDistances(std::span<const int> ids_s, const Eigen::MatrixXf& distances,
                          Workspace& w) {
  const size_t rows = ids_s.size();
  const size_t m = static_cast<size_t>(distances.rows());
  w.local.resize(rows * w.union_ids.size());
  float* out = w.local.data();
  for (int target : w.union_ids) {
    // Column `target` of the symmetric matrix read at rows ids_s.
    const float* column = distances.data() + static_cast<size_t>(target) * m;
    for (size_t i = 0; i < rows; ++i) out[i] = column[ids_s[i]];
    out += rows;
  }
}

// ThreadSanitizer instruments the ifunc resolver that picks a target_clones version,
// and the dynamic loader runs that resolver before TSan's runtime exists: every binary
// linking this file crashed at load. Under TSan only the default version is built.
#if defined(__SANITIZE_THREAD__)
#define CMAPS_AVX2_CLONES
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CMAPS_AVX2_CLONES
#endif
#endif
#ifndef CMAPS_AVX2_CLONES
#define CMAPS_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif

// One undirected edge {s, u} with weight w: the kernel block K(i, j) = K(s,u,t_i,t'_j)
// over supp(s) x supp(u) from the gathered distances, then accumulator_s += w K c_u and
// out_upper = w K^T c_s. Compiled for AVX2 as well, chosen at run time; both versions
// perform the same operations in the same order, so they give the same numbers.
CMAPS_AVX2_CLONES void ProcessEdge(size_t rows, const double* __restrict values_s,
                                   std::span<const int> positions,
                                   const double* __restrict values_u, double weight,
                                   float d_source, float inverse_two_sigma_sq,
                                   const float* __restrict local, float* __restrict block,
                                   double* __restrict accumulator_s,
                                   double* __restrict out_upper) {
  const size_t cols = positions.size();
  for (size_t j = 0; j < cols; ++j) {
    const float* __restrict d = local + static_cast<size_t>(positions[j]) * rows;
    float* __restrict k = block + j * rows;
    for (size_t i = 0; i < rows; ++i) {
      const float x = d[i] - d_source;
      k[i] = KernelExpNeg(x * x * inverse_two_sigma_sq);
    }
  }
  for (size_t j = 0; j < cols; ++j) {
    const float* __restrict column = block + j * rows;
    const double c = weight * values_u[j];
    for (size_t i = 0; i < rows; ++i)
      accumulator_s[i] += static_cast<double>(column[i]) * c;
    // Four interleaved partial sums (a fixed order, so the result is reproducible) let
    // the dot product vectorise.
    double partial[4] = {0.0, 0.0, 0.0, 0.0};
    size_t i = 0;
    for (; i + 4 <= rows; i += 4) {
      for (size_t l = 0; l < 4; ++l) {
        partial[l] += static_cast<double>(column[i + l]) * values_s[i + l];
      }
    }
    for (; i < rows; ++i) partial[0] += static_cast<double>(column[i]) * values_s[i];
    out_upper[j] = weight * ((partial[0] + partial[1]) + (partial[2] + partial[3]));
  }
}

}  // namespace

double EvaluateNeighborObjective(const SparseRows& rows, const SourceEdges& edges,
                                 const Eigen::MatrixXf& target_distances, double sigma,
                                 int num_threads, std::vector<double>* gradient) {
  const int m = rows.num_rows();
  std::vector<double> local_gradient;
  std::vector<double>& g = gradient != nullptr ? *gradient : local_gradient;
  g.assign(rows.values.size(), 0.0);
  // Where each edge writes w K^T c_s for its upper end (phase 1), summed into the upper
  // end's gradient in a fixed order (phase 2): no races, no dependence on threads.
  std::vector<int64_t> edge_out_offsets(edges.upper.size() + 1, 0);
  for (size_t e = 0; e < edges.upper.size(); ++e) {
    edge_out_offsets[e + 1] = edge_out_offsets[e] + rows.size(edges.upper[e]);
  }
  std::vector<double> edge_out(static_cast<size_t>(edge_out_offsets.back()), 0.0);
  std::vector<double> row_objective(m, 0.0);
  const float inverse_two_sigma_sq = static_cast<float>(1.0 / (2.0 * sigma * sigma));
  const int threads = num_threads > 0 ? num_threads : omp_get_max_threads();
  // Tiny problems are not worth waking a thread team.
  const bool parallel = threads > 1 && rows.ids.size() >= 8192;

#pragma omp parallel num_threads(threads) if (parallel)
  {
    Workspace w;
    w.slot_of_target.assign(static_cast<size_t>(target_distances.rows()), -1);
#pragma omp for schedule(dynamic, 4)
    for (int s = 0; s < m; ++s) {
      const int64_t begin = rows.offsets[s];
      const size_t n = static_cast<size_t>(rows.size(s));
      if (n == 0) continue;
      w.union_ids.clear();
      for (int64_t e = edges.offsets[s]; e < edges.offsets[s + 1]; ++e) {
        const int u = edges.upper[e];
        for (int64_t i = rows.offsets[u]; i < rows.offsets[u + 1]; ++i) {
          int& slot = w.slot_of_target[rows.ids[i]];
          if (slot < 0) {
            slot = static_cast<int>(w.union_ids.size());
            w.union_ids.push_back(rows.ids[i]);
          }
        }
      }
      if (w.union_ids.empty()) continue;
      GatherLocalDistances({rows.ids.data() + begin, n}, target_distances, w);
      const double* values_s = rows.values.data() + begin;
      double* accumulator = g.data() + begin;
      for (int64_t e = edges.offsets[s]; e < edges.offsets[s + 1]; ++e) {
        const int u = edges.upper[e];
        const int64_t u_begin = rows.offsets[u];
        const size_t nu = static_cast<size_t>(rows.size(u));
        if (nu == 0) continue;
        w.positions.resize(nu);
        for (size_t j = 0; j < nu; ++j) {
          w.positions[j] = w.slot_of_target[rows.ids[u_begin + j]];
        }
        w.block.resize(n * nu);
        ProcessEdge(n, values_s, w.positions, rows.values.data() + u_begin,
                    edges.weight[e], edges.distance[e], inverse_two_sigma_sq,
                    w.local.data(), w.block.data(), accumulator,
                    edge_out.data() + edge_out_offsets[e]);
      }
      for (int target : w.union_ids) w.slot_of_target[target] = -1;
      // Only the edges where s is the smaller end: each edge counted once, F = sum_e
      // w c_s K c_u.
      double sum = 0.0;
      for (size_t i = 0; i < n; ++i) sum += values_s[i] * accumulator[i];
      row_objective[s] = sum;
    }
#pragma omp for schedule(dynamic, 16)
    for (int u = 0; u < m; ++u) {
      const int64_t begin = rows.offsets[u];
      const int64_t n = rows.size(u);
      if (n == 0) continue;
      for (int64_t k = edges.incoming_offsets[u]; k < edges.incoming_offsets[u + 1];
           ++k) {
        const double* in = edge_out.data() + edge_out_offsets[edges.incoming[k]];
        for (int64_t i = 0; i < n; ++i) g[begin + i] += in[i];
      }
    }
  }
  // Summed in row order so that F does not depend on the thread schedule.
  double total = 0.0;
  for (double value : row_objective) total += value;
  return total;
}

}  // namespace cmaps::sync_internal
