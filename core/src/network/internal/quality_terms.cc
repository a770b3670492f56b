// Quality kernels (eqs 16-17); see quality_terms.h and cmaps/network/quality.h.
#include "network/internal/quality_terms.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "absl/container/flat_hash_set.h"
#include "cmaps/base/random_subset.h"

namespace cmaps::network_internal {

void TermSum::Merge(const TermSum& o) {
  sum += o.sum;
  max = std::max(max, o.max);
  count += o.count;
  unmapped += o.unmapped;
}

TermSum NeighborTerms(const Eigen::MatrixXf& di, const KnnGraph& a_i,
                      const Eigen::MatrixXf& dj, std::span<const int> phi, double sigma) {
  TermSum t;
  const double inv = 1.0 / sigma;
  for (int s = 0; s < a_i.num_points(); ++s) {
    const int ts = phi[s];
    for (int n : a_i.neighbors(s)) {
      const int tn = phi[n];
      if (ts < 0 || tn < 0) {
        ++t.unmapped;
        continue;
      }
      const double v = std::abs(static_cast<double>(di(s, n)) - dj(ts, tn)) * inv;
      t.sum += v;
      t.max = std::max(t.max, v);
      ++t.count;
    }
  }
  return t;
}

TermSum CycleTerms(const Eigen::MatrixXf& da, std::span<const int> first,
                   std::span<const int> second, std::span<const int> third,
                   double sigma) {
  TermSum t;
  const double inv = 1.0 / sigma;
  const int m = static_cast<int>(first.size());
  for (int s = 0; s < m; ++s) {
    int x = first[s];
    if (x >= 0) x = second[x];
    if (x >= 0 && !third.empty()) x = third[x];
    if (x < 0) {
      ++t.unmapped;
      continue;
    }
    const double v = da(s, x) * inv;
    t.sum += v;
    t.max = std::max(t.max, v);
    ++t.count;
  }
  return t;
}

std::vector<Cycle> ChooseCycles(int n, int length, int max_count, uint64_t seed,
                                int64_t* total) {
  const int64_t nn = n;
  const int64_t count = length == 2 ? nn * (nn - 1) : nn * (nn - 1) * (nn - 2);
  *total = std::max<int64_t>(count, 0);
  std::vector<Cycle> cycles;
  if (count <= 0) return cycles;
  if (count <= max_count) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        if (b == a) continue;
        if (length == 2) {
          cycles.push_back({a, b, -1});
          continue;
        }
        for (int c = 0; c < n; ++c) {
          if (c != a && c != b) cycles.push_back({a, b, c});
        }
      }
    }
    return cycles;
  }
  // Distinct uniform draws; count > max_count, so this terminates quickly.
  std::mt19937_64 rng(seed ^ (static_cast<uint64_t>(length) * 0x9E3779B97F4A7C15ULL));
  absl::flat_hash_set<int64_t> seen;
  while (static_cast<int>(cycles.size()) < max_count) {
    const int a = static_cast<int>(rng() % nn);
    int b = static_cast<int>(rng() % (nn - 1));
    if (b >= a) ++b;
    int c = -1;
    if (length == 3) {
      c = static_cast<int>(rng() % (nn - 2));
      for (int skip : {std::min(a, b), std::max(a, b)}) {
        if (c >= skip) ++c;
      }
    }
    const int64_t key = (static_cast<int64_t>(a) * nn + b) * nn + (c < 0 ? 0 : c);
    if (seen.insert(key).second) cycles.push_back({a, b, c});
  }
  std::sort(cycles.begin(), cycles.end(), [](const Cycle& x, const Cycle& y) {
    return std::tie(x.a, x.b, x.c) < std::tie(y.a, y.b, y.c);
  });
  return cycles;
}

std::vector<int> ChooseTargets(int n, int budget, uint64_t seed) {
  const int count = budget == 0 ? n : std::max(4, budget / std::max(n, 1));
  return RandomSubset(n, count, seed ^ 0xD1B54A32D192ED03ULL);
}

TermSum EvaluateCycle(std::span<const Shape> shapes, const PhiView& phi, const Cycle& c,
                      double sigma) {
  if (c.c < 0) {
    return CycleTerms(shapes[c.a].distances, phi(c.a, c.b), phi(c.b, c.a), {}, sigma);
  }
  return CycleTerms(shapes[c.a].distances, phi(c.a, c.b), phi(c.b, c.c), phi(c.c, c.a),
                    sigma);
}

QualityReport Aggregate(int n, const std::vector<TermSum>& map_sums,
                        const std::vector<Cycle>& two,
                        const std::vector<TermSum>& two_sums,
                        const std::vector<Cycle>& three,
                        const std::vector<TermSum>& three_sums, int64_t total_two,
                        int64_t total_three, double sigma) {
  QualityReport r;
  r.sigma = sigma;
  r.per_shape.resize(n);
  std::vector<TermSum> shape_nb(n);
  TermSum all_nb;
  double map_mean_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const TermSum& t = map_sums[static_cast<size_t>(i) * n + j];
      shape_nb[i].Merge(t);
      r.per_shape[i].map_max = std::max(r.per_shape[i].map_max, t.mean());
      r.qual_nb = std::max(r.qual_nb, t.mean());
      map_mean_sum += t.mean();
      ++r.num_maps;
    }
    all_nb.Merge(shape_nb[i]);
    r.per_shape[i].neighbor = {shape_nb[i].mean(), shape_nb[i].max};
  }
  r.neighbor = {all_nb.mean(), all_nb.max};
  r.mean_map_nb = r.num_maps > 0 ? map_mean_sum / r.num_maps : 0.0;
  r.unmapped_terms = all_nb.unmapped;

  // Cycles: per shape and overall, 2- and 3-cycles weighted equally in the means.
  std::vector<TermSum> shape_two(n), shape_three(n);
  TermSum all_two, all_three;
  auto add = [&](const std::vector<Cycle>& cycles, const std::vector<TermSum>& sums,
                 std::vector<TermSum>* per_shape, TermSum* all) {
    for (size_t k = 0; k < cycles.size(); ++k) {
      const int a = cycles[k].a;
      (*per_shape)[a].Merge(sums[k]);
      all->Merge(sums[k]);
      r.per_shape[a].cycle_max = std::max(r.per_shape[a].cycle_max, sums[k].mean());
      r.qual_cycle = std::max(r.qual_cycle, sums[k].mean());
    }
  };
  add(two, two_sums, &shape_two, &all_two);
  add(three, three_sums, &shape_three, &all_three);
  auto balanced = [](const TermSum& x, const TermSum& y) {
    if (x.count == 0) return y.mean();
    if (y.count == 0) return x.mean();
    return 0.5 * (x.mean() + y.mean());
  };
  for (int i = 0; i < n; ++i) {
    r.per_shape[i].cycle = {balanced(shape_two[i], shape_three[i]),
                            std::max(shape_two[i].max, shape_three[i].max)};
  }
  r.cycle = {balanced(all_two, all_three), std::max(all_two.max, all_three.max)};
  r.unmapped_terms += all_two.unmapped + all_three.unmapped;
  r.num_two_cycles = static_cast<int>(two.size());
  r.num_three_cycles = static_cast<int>(three.size());
  r.total_two_cycles = total_two;
  r.total_three_cycles = total_three;
  r.cycles_sampled = static_cast<int64_t>(two.size()) < total_two ||
                     static_cast<int64_t>(three.size()) < total_three;
  return r;
}

}  // namespace cmaps::network_internal
